#pragma once
// A prism obstacle: a building, shed or barn given as a polygon (issue 28).
// Its solid is the footprint polygon extruded from below the terrain up to
// top_z = the highest terrain under the footprint + height. Every rule that
// tests a path against one (the J_safe term, the clearance and collision
// checks) is exact for straight segments, so that it holds on any polyline,
// the dense flown trajectory included (docs/prisms.md).
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "uavplan/geometry/polygon.hpp"
#include "uavplan/geometry/vec.hpp"
#include "uavplan/world/terrain.hpp"

namespace uavplan::world {

struct Prism {
  std::string id;
  geometry::Polygon footprint;  ///< ENU, counter-clockwise, simple, no repeated closing vertex
  double height = 0;            ///< h above the terrain
  double severity = 1;          ///< s, as a cylinder's
  double base_z = 0;            ///< the highest terrain under the footprint, set when the world is built
  /// Extra clearance the planner keeps (the planning margin); 0 in every
  /// mission as loaded: it widens the prism the way the margin widens a tree.
  double buffer_m = 0;

  [[nodiscard]] double top_z() const { return base_z + height; }
};

/// The highest terrain under `footprint`: the largest corner of every grid
/// cell its bounding box touches (bilinear terrain never exceeds a cell's
/// corners, so this is an upper bound), the flat height on flat terrain.
[[nodiscard]] double highest_terrain_under(const Terrain& terrain, const geometry::Polygon& footprint);

/// The footprint made counter-clockwise, its repeated closing vertex
/// dropped.
[[nodiscard]] geometry::Polygon normalized_footprint(geometry::Polygon footprint);

/// Signed distance from the segment a -> b to the solid prism (widened by
/// buffer_m, as a margin widens a tree: the distance less buffer_m): the exact
/// distance when the segment stays outside it; when it enters, minus the
/// depth of its deepest point among the midpoints of the pieces inside (the
/// sign is exact, the depth a lower bound). `closest`, when given, gets the
/// point of the segment that gave the answer.
[[nodiscard]] double segment_signed_distance(const Prism& prism, const Vec3& a, const Vec3& b, Vec3* closest = nullptr);

/// The J_safe cost of segment a -> b against the prism, unweighted and
/// without its severity (docs/prisms.md, in the spirit of cost-model.md
/// section 2): clip the segment to z < top_z + R (R = r_safe + buffer_m),
/// project it; l = its length inside the footprint widened by R (the
/// rounded offset), d = its signed horizontal distance to the footprint
/// (negative inside: minus the depth of the midpoint of each piece inside,
/// the deepest); cost = l (R - d). Zero when it keeps R away.
[[nodiscard]] double segment_prism_cost(const Prism& prism, const Vec3& a, const Vec3& b, double r_safe);

/// Horizontal distance from the segment a -> b to the footprint (0 when
/// they meet), exact.
[[nodiscard]] double footprint_distance(const geometry::Polygon& footprint, const Vec2& a, const Vec2& b);

/// A uniform grid over the prisms' footprint boxes, each widened by
/// `reach`: which prisms can a segment come within `reach` of, without a
/// scan of all of them. Holds indices into the vector it was built from
/// (which must outlive it).
class PrismIndex {
 public:
  PrismIndex() = default;
  PrismIndex(const std::vector<Prism>& prisms, double reach);

  [[nodiscard]] bool empty() const { return boxes_.empty(); }
  [[nodiscard]] std::size_t size() const { return boxes_.size(); }
  /// The indices (ascending, each once) of the prisms whose widened box
  /// overlaps the box of a -> b widened by `extra` more.
  void near(const Vec2& a, const Vec2& b, double extra, std::vector<std::size_t>& out) const;

 private:
  struct Box {
    double x_lo, x_hi, y_lo, y_hi;
  };
  std::vector<Box> boxes_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  long cols_ = 0, rows_ = 0;
  std::vector<std::vector<std::size_t>> cells_;
};

}  // namespace uavplan::world
