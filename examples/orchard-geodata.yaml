# The orchard mission with its field data loaded through GDAL: trees from a
# Google Earth KML, terrain from a GeoTIFF DEM (written by make_geodata.py).
name: nha-trang-orchard-field-data
frame: geodetic
area:
  corners: [[12.233106, 109.114506], [12.233563, 109.115220]]
  ref_alt_m: 10.0
  height_m: 30.0
terrain: {dem: orchard-dem.tif}   # GeoTIFF, UTM 49N, elevations AMSL
start: {lat: 12.233194, lon: 109.114557, agl_m: 2.0}
goal:  {lat: 12.233411, lon: 109.115187, agl_m: 2.0}
altitude_band_m: [0.5, 4.0]
obstacles_from:
  file: orchard-trees.kml   # placemarks; radius_m, height_m as ExtendedData
  radius_m: 1.5             # defaults for placemarks without them
  height_m: 6.0
vehicle:
  safety_radius_m: 0.5
  cruise_speed_mps: 3.0
  energy: {p_hover_w: 222, alpha: 0.2, beta: 2.0, e_max_j: 277000, dt_s: 0.2}
weights: {range: 1, safe: 10, task: 10, energy: 1000}
planner:
  algorithm: gepso
  waypoints: 10
  particles: 100
  iterations: 100
  seed: 1
  islands: 4
  migration: {interval: 10, migrants: 2, timeout_ms: 200}
  deadline_s: 10
