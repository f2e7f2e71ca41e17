# A mission in the local ENU frame: a 60 m x 40 m field with masts and poles.
name: enu-field
frame: enu
area: {size_m: [60.0, 40.0], ref_alt_m: 0.0, height_m: 20.0}
terrain: {flat_m: 0.0}
start: {x: 3.0, y: 3.0, agl_m: 2.0}
goal: {x: 57.0, y: 37.0, agl_m: 2.5}
altitude_band_m: [0.5, 4.0]
obstacles:
  - {id: mast-1, x: 15.0, y: 10.0, radius_m: 2.0, height_m: 12.0}
  - {id: mast-2, x: 30.0, y: 20.0, radius_m: 3.0, height_m: 15.0, severity: 2.0}
  - {id: pole-1, x: 45.0, y: 28.0, radius_m: 1.0, height_m: 8.0}
  - {id: pole-2, x: 22.0, y: 27.0, radius_m: 1.5, height_m: 6.0}
  - {id: shed, x: 40.0, y: 12.0, radius_m: 4.0, height_m: 3.0}
planner: {algorithm: gepso, waypoints: 6, particles: 60, iterations: 80, seed: 7, islands: 2}
