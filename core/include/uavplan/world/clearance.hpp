#pragma once
// Exact clearance between a path and the obstacles (cost-model.md section 6):
// does the capsule of radius r_safe around each segment touch a cylinder
// (radius r_k, from the terrain at its centre up to its top) or a prism
// (a building's footprint up to its top, prism.hpp)?
//
// Computed in closed form rather than by FCL: the signed distance from a
// point to a solid vertical cylinder is convex, so along a segment it has one
// minimum, found by golden-section search to rounding precision. FCL's
// GJK/EPA aborts (libccd assertions) on some ordinary segments and on huge
// coordinates; this code has no input that can abort it. FCL answers the
// world model's clearance service (fcl_clearance.hpp), checked against this.
#include <cstddef>
#include <optional>
#include <vector>

#include "uavplan/geometry/centre_grid.hpp"
#include "uavplan/geometry/vec.hpp"
#include "uavplan/world/world.hpp"

namespace uavplan::world {

/// Signed distance from `p` to the solid cylinder `c` (negative inside).
[[nodiscard]] double signed_distance(const Cylinder& c, const Vec3& p);

/// Smallest signed distance from the segment a -> b to the solid cylinder.
[[nodiscard]] double segment_signed_distance(const Cylinder& c, const Vec3& a, const Vec3& b);

/// Where a path comes closest to an obstacle.
struct ClosestApproach {
  std::size_t segment = 0;    ///< j of segment W_j -> W_{j+1}
  std::size_t obstacle = 0;   ///< index into World::obstacles, or World::prisms when `prism`
  bool prism = false;         ///< the obstacle is a prism (a building)
  Vec3 where = Vec3::Zero();  ///< the point of the segment closest to it
  double clearance_m = 0;     ///< signed distance minus r_safe (< 0: the capsule overlaps)
};

class ClearanceChecker {
 public:
  ClearanceChecker(const World& world, double safety_radius_m);

  /// True when no segment's capsule touches any cylinder or prism.
  [[nodiscard]] bool collision_free(const Path& path) const;
  /// Smallest distance between the path polyline and any cylinder, minus
  /// r_safe (negative when a capsule penetrates). +inf with no obstacles.
  [[nodiscard]] double min_clearance_m(const Path& path) const;
  /// The closest approach over the whole path; nullopt with no obstacles.
  [[nodiscard]] std::optional<ClosestApproach> closest_approach(const Path& path) const;

 private:
  // Calls visit(k) for every obstacle whose centre lies within `reach` of the
  // segment's horizontal projection (and maybe a few more), until visit
  // returns false.
  template <class Visit>
  void for_each_near(const Vec3& a, const Vec3& b, double reach, Visit&& visit) const;

  std::vector<Cylinder> cylinders_;
  std::vector<Prism> prisms_;
  PrismIndex prism_index_;  // over prisms_, boxes widened by r_safe (+ each one's buffer)
  double safety_radius_ = 0;
  double max_radius_ = 0;
  geometry::CentreGrid grid_;  ///< obstacle indices by centre
};

}  // namespace uavplan::world
