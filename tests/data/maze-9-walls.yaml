# Nine walls of overlapping poles (r 2 m, 3 m apart, height 20 m) across a
# 100 m x 21 m field at x = 10, 20, ..., 90; each wall has one gap (a pole
# left out: 1 m between the safety margins, r_safe 0.5), at y = 18 and y = 3
# in turn. The routes take the swarm through at once; OMPL's RRT* needs
# seconds to find a first path (tests: compare-when-rrtstar-finds-no-path).
name: maze-9-walls
frame: enu
area: {size_m: [100, 21], height_m: 10}
start: {x: 2, y: 10, agl_m: 2}
goal: {x: 98, y: 10, agl_m: 2}
obstacles:
  - {id: w0-0, x: 10, y: 0, radius_m: 2, height_m: 20}
  - {id: w0-3, x: 10, y: 3, radius_m: 2, height_m: 20}
  - {id: w0-6, x: 10, y: 6, radius_m: 2, height_m: 20}
  - {id: w0-9, x: 10, y: 9, radius_m: 2, height_m: 20}
  - {id: w0-12, x: 10, y: 12, radius_m: 2, height_m: 20}
  - {id: w0-15, x: 10, y: 15, radius_m: 2, height_m: 20}
  - {id: w0-21, x: 10, y: 21, radius_m: 2, height_m: 20}
  - {id: w1-0, x: 20, y: 0, radius_m: 2, height_m: 20}
  - {id: w1-6, x: 20, y: 6, radius_m: 2, height_m: 20}
  - {id: w1-9, x: 20, y: 9, radius_m: 2, height_m: 20}
  - {id: w1-12, x: 20, y: 12, radius_m: 2, height_m: 20}
  - {id: w1-15, x: 20, y: 15, radius_m: 2, height_m: 20}
  - {id: w1-18, x: 20, y: 18, radius_m: 2, height_m: 20}
  - {id: w1-21, x: 20, y: 21, radius_m: 2, height_m: 20}
  - {id: w2-0, x: 30, y: 0, radius_m: 2, height_m: 20}
  - {id: w2-3, x: 30, y: 3, radius_m: 2, height_m: 20}
  - {id: w2-6, x: 30, y: 6, radius_m: 2, height_m: 20}
  - {id: w2-9, x: 30, y: 9, radius_m: 2, height_m: 20}
  - {id: w2-12, x: 30, y: 12, radius_m: 2, height_m: 20}
  - {id: w2-15, x: 30, y: 15, radius_m: 2, height_m: 20}
  - {id: w2-21, x: 30, y: 21, radius_m: 2, height_m: 20}
  - {id: w3-0, x: 40, y: 0, radius_m: 2, height_m: 20}
  - {id: w3-6, x: 40, y: 6, radius_m: 2, height_m: 20}
  - {id: w3-9, x: 40, y: 9, radius_m: 2, height_m: 20}
  - {id: w3-12, x: 40, y: 12, radius_m: 2, height_m: 20}
  - {id: w3-15, x: 40, y: 15, radius_m: 2, height_m: 20}
  - {id: w3-18, x: 40, y: 18, radius_m: 2, height_m: 20}
  - {id: w3-21, x: 40, y: 21, radius_m: 2, height_m: 20}
  - {id: w4-0, x: 50, y: 0, radius_m: 2, height_m: 20}
  - {id: w4-3, x: 50, y: 3, radius_m: 2, height_m: 20}
  - {id: w4-6, x: 50, y: 6, radius_m: 2, height_m: 20}
  - {id: w4-9, x: 50, y: 9, radius_m: 2, height_m: 20}
  - {id: w4-12, x: 50, y: 12, radius_m: 2, height_m: 20}
  - {id: w4-15, x: 50, y: 15, radius_m: 2, height_m: 20}
  - {id: w4-21, x: 50, y: 21, radius_m: 2, height_m: 20}
  - {id: w5-0, x: 60, y: 0, radius_m: 2, height_m: 20}
  - {id: w5-6, x: 60, y: 6, radius_m: 2, height_m: 20}
  - {id: w5-9, x: 60, y: 9, radius_m: 2, height_m: 20}
  - {id: w5-12, x: 60, y: 12, radius_m: 2, height_m: 20}
  - {id: w5-15, x: 60, y: 15, radius_m: 2, height_m: 20}
  - {id: w5-18, x: 60, y: 18, radius_m: 2, height_m: 20}
  - {id: w5-21, x: 60, y: 21, radius_m: 2, height_m: 20}
  - {id: w6-0, x: 70, y: 0, radius_m: 2, height_m: 20}
  - {id: w6-3, x: 70, y: 3, radius_m: 2, height_m: 20}
  - {id: w6-6, x: 70, y: 6, radius_m: 2, height_m: 20}
  - {id: w6-9, x: 70, y: 9, radius_m: 2, height_m: 20}
  - {id: w6-12, x: 70, y: 12, radius_m: 2, height_m: 20}
  - {id: w6-15, x: 70, y: 15, radius_m: 2, height_m: 20}
  - {id: w6-21, x: 70, y: 21, radius_m: 2, height_m: 20}
  - {id: w7-0, x: 80, y: 0, radius_m: 2, height_m: 20}
  - {id: w7-6, x: 80, y: 6, radius_m: 2, height_m: 20}
  - {id: w7-9, x: 80, y: 9, radius_m: 2, height_m: 20}
  - {id: w7-12, x: 80, y: 12, radius_m: 2, height_m: 20}
  - {id: w7-15, x: 80, y: 15, radius_m: 2, height_m: 20}
  - {id: w7-18, x: 80, y: 18, radius_m: 2, height_m: 20}
  - {id: w7-21, x: 80, y: 21, radius_m: 2, height_m: 20}
  - {id: w8-0, x: 90, y: 0, radius_m: 2, height_m: 20}
  - {id: w8-3, x: 90, y: 3, radius_m: 2, height_m: 20}
  - {id: w8-6, x: 90, y: 6, radius_m: 2, height_m: 20}
  - {id: w8-9, x: 90, y: 9, radius_m: 2, height_m: 20}
  - {id: w8-12, x: 90, y: 12, radius_m: 2, height_m: 20}
  - {id: w8-15, x: 90, y: 15, radius_m: 2, height_m: 20}
  - {id: w8-21, x: 90, y: 21, radius_m: 2, height_m: 20}
planner: {particles: 20, iterations: 20, islands: 1, seed: 1}
