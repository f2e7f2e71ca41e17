#pragma once
// Small missions built in code for the unit tests.
#include "uavplan/mission/mission.hpp"

namespace uavplan::test {

/// 40 x 30 x 20 m, flat ground at 0, band [0.5, 4], default vehicle and weights.
inline mission::Mission flat_mission() {
  mission::Mission m;
  m.name = "unit";
  m.world.area.x_max_m = 40;
  m.world.area.y_max_m = 30;
  m.world.area.height_m = 20;
  m.start = {2, 2, 2};
  m.goal = {38, 28, 2};
  return m;
}

/// Adds a cylinder with its base on the mission's terrain.
inline void add_cylinder(mission::Mission& m, double x, double y, double radius, double height, double severity = 1) {
  world::Cylinder c;
  c.id = "c";
  c.id += std::to_string(m.world.obstacles.size());  // not "c" + ...: GCC 12 -Wrestrict false positive
  c.center = {x, y};
  c.radius = radius;
  c.height = height;
  c.severity = severity;
  m.world.obstacles.push_back(c);
  m.world.settle_obstacles_on_terrain();
}

}  // namespace uavplan::test
