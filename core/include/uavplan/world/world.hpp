#pragma once
// Everything static the planner needs to know about the operating area.
#include <vector>

#include "uavplan/geometry/polygon.hpp"
#include "uavplan/world/cylinder.hpp"
#include "uavplan/world/prism.hpp"
#include "uavplan/world/terrain.hpp"

namespace uavplan::world {

/// The operating area. The decision box of the optimiser is
/// [x_min, width] x [y_min, depth] x [0, height]; a rectangular field is that
/// box (x_min = y_min = 0), a polygon field (three or more corners) is
/// `polygon` and the box is its bounding box.
struct Area {
  // The decision box [x_min_m, x_max_m] x [y_min_m, y_max_m] x [0, height_m], ENU.
  double x_min_m = 0;
  double y_min_m = 0;
  double x_max_m = 0;
  double y_max_m = 0;
  double height_m = 0;
  geometry::Polygon polygon;  ///< empty: the rectangle is the area

  [[nodiscard]] bool is_polygon() const { return !polygon.empty(); }
  [[nodiscard]] bool in_box_xy(double x, double y) const {
    return x >= x_min_m && x <= x_max_m && y >= y_min_m && y <= y_max_m;
  }
  /// Inside the closed area: the polygon where there is one, else the box.
  [[nodiscard]] bool contains_xy(double x, double y) const {
    return is_polygon() ? in_box_xy(x, y) && geometry::contains(polygon, {x, y}) : in_box_xy(x, y);
  }
  /// The area's outline, counter-clockwise or as given (the box's corners
  /// for a rectangle).
  [[nodiscard]] geometry::Polygon outline() const {
    if (is_polygon()) return polygon;
    return {{x_min_m, y_min_m}, {x_max_m, y_min_m}, {x_max_m, y_max_m}, {x_min_m, y_max_m}};
  }
};

struct World {
  Area area;
  Terrain terrain = Terrain::flat(0);
  std::vector<Cylinder> obstacles;
  std::vector<Prism> prisms;  ///< buildings: polygon footprints with a height (prism.hpp)

  /// Sets every cylinder's base to the terrain height at its centre and
  /// every prism's to the highest terrain under its footprint.
  void settle_obstacles_on_terrain();
};

}  // namespace uavplan::world
