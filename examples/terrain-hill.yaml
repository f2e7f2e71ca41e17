# A mission over gridded terrain (ESRI ASCII, elevations AMSL): a hill of
# 6 m rises towards the goal, so the altitude band follows the ground.
name: terrain-hill
frame: enu
area: {size_m: [90.0, 60.0], ref_alt_m: 100.0, height_m: 25.0}
terrain: {grid: terrain-hill.asc}
start: {x: 4.0, y: 4.0, agl_m: 2.0}
goal: {x: 80.0, y: 50.0, agl_m: 2.0}
altitude_band_m: [0.5, 4.0]
obstacles:
  - {id: oak, x: 30.0, y: 20.0, radius_m: 3.0, height_m: 10.0}
  - {id: pine, x: 55.0, y: 35.0, radius_m: 2.0, height_m: 12.0}
planner: {algorithm: gepso, waypoints: 8, particles: 80, iterations: 100, seed: 3, islands: 2}
