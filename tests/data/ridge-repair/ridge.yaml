name: ridge-with-trees
frame: geodetic
area:
  corners: [[14.887017528, 137.020342668], [14.887017528, 137.021271978], [14.887559790, 137.021271978], [14.887559790, 137.020342668]]
  ref_alt_m: 0.0
  height_m: 40.0
terrain: {grid: ridge.asc}
start: {lat: 14.887246289, lon: 137.020389134, agl_m: 2.0}
goal: {lat: 14.887220706, lon: 137.021225513, agl_m: 2.0}
altitude_band_m: [0.5, 4.0]
obstacles:
  - {id: t0, lat: 14.887068820, lon: 137.020721259, radius_m: 0.99, height_m: 6.92}
  - {id: t1, lat: 14.887342767, lon: 137.020743608, radius_m: 1.01, height_m: 5.99}
  - {id: t2, lat: 14.887269909, lon: 137.020930620, radius_m: 0.92, height_m: 6.86}
  - {id: t3, lat: 14.887237021, lon: 137.020710115, radius_m: 0.93, height_m: 7.75}
  - {id: t4, lat: 14.887280999, lon: 137.020877710, radius_m: 1.30, height_m: 5.29}
  - {id: t5, lat: 14.887472401, lon: 137.020959184, radius_m: 1.37, height_m: 5.06}
  - {id: t6, lat: 14.887431986, lon: 137.020947981, radius_m: 1.35, height_m: 5.32}
  - {id: t7, lat: 14.887148744, lon: 137.020923265, radius_m: 1.39, height_m: 5.31}
  - {id: t8, lat: 14.887267129, lon: 137.020648999, radius_m: 1.26, height_m: 6.27}
  - {id: t9, lat: 14.887188145, lon: 137.020647063, radius_m: 1.00, height_m: 6.76}
  - {id: t10, lat: 14.887347110, lon: 137.020882521, radius_m: 0.92, height_m: 6.57}
vehicle: {safety_radius_m: 0.5, cruise_speed_mps: 3.0}

