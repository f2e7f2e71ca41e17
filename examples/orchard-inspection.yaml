# An orchard inspection (issue 30): the paper's orchard, 12 trees to look
# at from beside their rows (1 m beyond r + r_safe, east or west of each),
# in the order of least energy-aware J, back to the start, keeping 2 m from
# a house at the field's south-east corner. The trees are the synthetic
# layout of orchard.yaml.
name: orchard-inspection
frame: geodetic
area:
  corners: [[12.233106, 109.114506], [12.233563, 109.115220]]
  ref_alt_m: 0.0
  height_m: 30.0
terrain: {flat_m: 0.0}
start: {lat: 12.233194, lon: 109.114557, agl_m: 2.0}
goal: start                      # back to where it began: a round trip
altitude_band_m: [0.5, 4.0]
obstacles:
  - {id: tree-01, lat: 12.2331484, lon: 109.1146292, radius_m: 1.4, height_m: 5.0}
  - {id: tree-02, lat: 12.2332208, lon: 109.1146402, radius_m: 1.5, height_m: 7.5}
  - {id: tree-03, lat: 12.2332931, lon: 109.1146292, radius_m: 1.6, height_m: 6.5}
  - {id: tree-04, lat: 12.2333654, lon: 109.1146402, radius_m: 1.7, height_m: 5.5}
  - {id: tree-05, lat: 12.2334377, lon: 109.1146292, radius_m: 1.8, height_m: 8.0}
  - {id: tree-06, lat: 12.2335100, lon: 109.1146402, radius_m: 1.9, height_m: 7.0}
  - {id: tree-07, lat: 12.2331801, lon: 109.1147211, radius_m: 1.4, height_m: 6.0}
  - {id: tree-08, lat: 12.2332524, lon: 109.1147321, radius_m: 1.5, height_m: 5.0}
  - {id: tree-09, lat: 12.2333247, lon: 109.1147211, radius_m: 1.6, height_m: 7.5}
  - {id: tree-10, lat: 12.2333970, lon: 109.1147321, radius_m: 1.7, height_m: 6.5}
  - {id: tree-11, lat: 12.2334694, lon: 109.1147211, radius_m: 1.8, height_m: 5.5}
  - {id: tree-12, lat: 12.2331394, lon: 109.1148240, radius_m: 1.9, height_m: 8.0}
  - {id: tree-13, lat: 12.2332117, lon: 109.1148130, radius_m: 1.4, height_m: 7.0}
  - {id: tree-14, lat: 12.2332841, lon: 109.1148240, radius_m: 1.5, height_m: 6.0}
  - {id: tree-15, lat: 12.2333564, lon: 109.1148130, radius_m: 1.6, height_m: 5.0}
  - {id: tree-16, lat: 12.2334287, lon: 109.1148240, radius_m: 1.7, height_m: 7.5}
  - {id: tree-17, lat: 12.2335010, lon: 109.1148130, radius_m: 1.8, height_m: 6.5}
  - {id: tree-18, lat: 12.2331711, lon: 109.1149159, radius_m: 1.9, height_m: 5.5}
  - {id: tree-19, lat: 12.2332434, lon: 109.1149049, radius_m: 1.4, height_m: 8.0}
  - {id: tree-20, lat: 12.2333157, lon: 109.1149159, radius_m: 1.5, height_m: 7.0}
  - {id: tree-21, lat: 12.2333880, lon: 109.1149049, radius_m: 1.6, height_m: 6.0}
  - {id: tree-22, lat: 12.2334604, lon: 109.1149159, radius_m: 1.7, height_m: 5.0}
  - {id: tree-23, lat: 12.2335327, lon: 109.1149049, radius_m: 1.8, height_m: 7.5}
  - {id: tree-24, lat: 12.2331304, lon: 109.1150078, radius_m: 1.9, height_m: 6.5}
  - {id: tree-25, lat: 12.2332027, lon: 109.1149968, radius_m: 1.4, height_m: 5.5}
  - {id: tree-26, lat: 12.2332751, lon: 109.1150078, radius_m: 1.5, height_m: 8.0}
  - {id: tree-27, lat: 12.2333474, lon: 109.1149968, radius_m: 1.6, height_m: 7.0}
  - {id: tree-28, lat: 12.2334197, lon: 109.1150078, radius_m: 1.7, height_m: 6.0}
  - {id: tree-29, lat: 12.2334920, lon: 109.1149968, radius_m: 1.8, height_m: 5.0}
vehicle:                   # a 3DR Solo class quadcopter, momentum-theory power (cost-model.md 4c)
  safety_radius_m: 0.5
  cruise_speed_mps: 3.0    # the paper's speed; speed_range_mps lets the planner choose
  energy: {model: momentum, e_max_j: 277000, reserve: 0.2}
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
visit:
  order: best                     # the order of least total J (exact up to 12 points, a bound beyond)
  points:
    - {id: inspect-02, tree: tree-02, side_deg: 90, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-04, tree: tree-04, side_deg: 270, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-06, tree: tree-06, side_deg: 90, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-08, tree: tree-08, side_deg: 270, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-10, tree: tree-10, side_deg: 90, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-13, tree: tree-13, side_deg: 270, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-15, tree: tree-15, side_deg: 90, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-17, tree: tree-17, side_deg: 270, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-20, tree: tree-20, side_deg: 90, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-22, tree: tree-22, side_deg: 270, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-25, tree: tree-25, side_deg: 90, standoff_m: 1.0, agl_m: 2.5}
    - {id: inspect-27, tree: tree-27, side_deg: 270, standoff_m: 1.0, agl_m: 2.5}
no_fly:
  - {id: house, corners: [[12.23312, 109.11508], [12.23312, 109.11516], [12.23320, 109.11516], [12.23320, 109.11508]], margin_m: 2.0}
