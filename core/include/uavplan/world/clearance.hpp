#pragma once
// Exact clearance between a path and the obstacles (cost-model.md section 6),
// answered by FCL: the capsule of radius r_safe around each segment against
// each cylinder, from the terrain at its centre up to its top.
#include <memory>

#include "uavplan/geometry/vec.hpp"
#include "uavplan/world/world.hpp"

namespace uavplan::world {

class ClearanceChecker {
 public:
  ClearanceChecker(const World& world, double safety_radius_m);
  ~ClearanceChecker();
  ClearanceChecker(ClearanceChecker&&) noexcept;
  ClearanceChecker& operator=(ClearanceChecker&&) noexcept;

  /// True when no segment's capsule touches any cylinder.
  [[nodiscard]] bool collision_free(const Path& path) const;
  /// Smallest distance between the path polyline and any cylinder surface,
  /// minus r_safe (negative when a capsule penetrates). +inf with no obstacles.
  [[nodiscard]] double min_clearance_m(const Path& path) const;

 private:
  struct Scene;
  std::unique_ptr<Scene> scene_;
};

}  // namespace uavplan::world
