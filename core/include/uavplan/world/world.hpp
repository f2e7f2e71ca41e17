#pragma once
// Everything static the planner needs to know about the operating area.
#include <vector>

#include "uavplan/world/cylinder.hpp"
#include "uavplan/world/terrain.hpp"

namespace uavplan::world {

/// The decision box of the optimiser: [0, width] x [0, depth] x [0, height].
struct Area {
  double width_m = 0;
  double depth_m = 0;
  double height_m = 0;

  [[nodiscard]] bool contains_xy(double x, double y) const { return x >= 0 && x <= width_m && y >= 0 && y <= depth_m; }
};

struct World {
  Area area;
  Terrain terrain = Terrain::flat(0);
  std::vector<Cylinder> obstacles;

  /// Sets every obstacle's base to the terrain height at its centre.
  void settle_obstacles_on_terrain();
};

}  // namespace uavplan::world
