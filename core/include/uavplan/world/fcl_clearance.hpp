#pragma once
// The clearance of cost-model.md section 6 answered by FCL 0.7, for the
// world model's clearance service: a broadphase manager (dynamic AABB tree)
// over fcl::Cylinder objects, and the capsule of radius r_safe around each
// segment queried against it with FCL's own GJK (GST_INDEP), unsigned.
//
// Why that mode: bench/fcl_gjk_study.cpp ran the 10^7 segments of the
// clearance unit test through each FCL solver (docs/results.md, "FCL's
// GJK against the closed form"). Signed distance aborts in both solvers:
// GST_INDEP asserts on an ordinary overlap (the 4th segment), libccd's EPA
// on the enu-field segment and at segment 1,404,180. Unsigned, both answer
// every segment; GST_INDEP's gap is within 1e-4 relative of the closed form
// on all but 14 of 7.1 M (worst 1.0e-3), libccd's on all but 180,000 (worst
// 0.375). So FCL answers "touches or not" and the gap; the depth of an
// overlap (a negative clearance) is not FCL's to give and comes from the
// closed form (clearance.hpp), which also cross-checks every answer.
// FCL's headers stay inside the .cpp.
#include <cstddef>
#include <memory>
#include <string>

#include "uavplan/geometry/vec.hpp"
#include "uavplan/world/clearance.hpp"
#include "uavplan/world/world.hpp"

namespace uavplan::world {

/// What FCL says of a path.
struct FclAnswer {
  bool collision_free = true;
  /// Smallest gap between a segment's capsule and a cylinder, when no
  /// capsule touches one (+inf with no obstacles); 0 when one touches.
  double min_gap_m = 0;
};

class FclClearance {
 public:
  FclClearance(const World& world, double safety_radius_m);
  ~FclClearance();
  FclClearance(const FclClearance&) = delete;
  FclClearance& operator=(const FclClearance&) = delete;

  [[nodiscard]] FclAnswer query(const Path& path) const;

 private:
  struct Scene;
  std::unique_ptr<Scene> scene_;
  double safety_radius_ = 0;
};

/// FCL's answer, cross-checked against the closed form.
struct CheckedClearance {
  bool collision_free = true;
  double min_clearance_m = 0;  ///< < 0: the depth of the deepest overlap (closed form)
  bool agree = true;           ///< FCL and the closed form gave the same verdict and gap
  std::string disagreement;    ///< what differed, when they do not agree
};

/// Agreement: the same verdict, and where apart the same gap within
/// kFclGapTolerance relative (GJK stops at 1e-6; 2e-6 was measured). Where
/// they disagree the answer is the cautious one of the two: not free if
/// either says it touches, and the smaller clearance.
inline constexpr double kFclGapTolerance = 1e-4;
[[nodiscard]] CheckedClearance cross_checked(const FclClearance& fcl, const ClearanceChecker& exact, const Path& path);

}  // namespace uavplan::world
