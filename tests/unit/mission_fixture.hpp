#pragma once
// Small missions built in code for the unit tests.
#include <cmath>
#include <cstdint>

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

namespace uavplan::test {

/// A corridor `length_m` x `width_m` with `trees` trees of radius 1.0-1.7 m
/// scattered in it (issue 29's long missions), start and goal at its ends,
/// the same on every platform (splitmix64), the default preset, `auto`
/// waypoints.
inline mission::Mission corridor_mission(double length_m, int trees, double width_m = 40, std::uint64_t seed = 29) {
  mission::Mission m = flat_mission();
  m.name = "corridor";
  m.world.area.x_max_m = length_m;
  m.world.area.y_max_m = width_m;
  m.start = {3, 0.4 * width_m, 2};
  m.goal = {length_m - 3, 0.6 * width_m, 2};
  std::uint64_t state = seed;
  const auto uniform = [&](double lo, double hi) {
    state += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return lo + (hi - lo) * static_cast<double>((z ^ (z >> 31)) >> 11) / 9007199254740992.0;
  };
  while (static_cast<int>(m.world.obstacles.size()) < trees) {
    const double x = uniform(8, length_m - 8), y = uniform(2, width_m - 2), r = uniform(1.0, 1.7);
    const auto far = [&](const Vec3& p) { return std::hypot(p.x() - x, p.y() - y) > r + 2; };
    if (far(m.start) && far(m.goal)) add_cylinder(m, x, y, r, 7);
  }
  return m;
}

}  // namespace uavplan::test
