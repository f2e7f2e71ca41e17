// The exact FCL clearance of cost-model.md section 6.
#include <gtest/gtest.h>

#include "mission_fixture.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/world/clearance.hpp"

using namespace uavplan;

namespace {
world::World one_pole() {
  auto m = test::flat_mission();
  test::add_cylinder(m, 20, 10, 1.0, 5.0);  // r = 1, top at 5
  return m.world;
}
}  // namespace

TEST(Clearance, CapsuleTouchingTheCylinderCollides) {
  const world::ClearanceChecker c(one_pole(), 0.5);
  EXPECT_FALSE(c.collision_free({{10, 11.45, 2}, {30, 11.45, 2}}));  // 1.45 < r + r_safe
  EXPECT_TRUE(c.collision_free({{10, 11.55, 2}, {30, 11.55, 2}}));
}

TEST(Clearance, PassingAboveTheTopIsFree) {
  const world::ClearanceChecker c(one_pole(), 0.5);
  EXPECT_FALSE(c.collision_free({{10, 10, 5.4}, {30, 10, 5.4}}));
  EXPECT_TRUE(c.collision_free({{10, 10, 5.6}, {30, 10, 5.6}}));
}

TEST(Clearance, ZeroLengthSegmentIsASphere) {
  const world::ClearanceChecker c(one_pole(), 0.5);
  EXPECT_FALSE(c.collision_free({{21.4, 10, 2}, {21.4, 10, 2}}));
  EXPECT_TRUE(c.collision_free({{21.6, 10, 2}, {21.6, 10, 2}}));
}

TEST(Clearance, MinimumClearanceIsTheGapToTheSurface) {
  const world::ClearanceChecker c(one_pole(), 0.5);
  // Passing 3 m from the axis: 3 - r - r_safe = 1.5.
  EXPECT_NEAR(c.min_clearance_m({{10, 13, 2}, {30, 13, 2}}), 1.5, 1e-3);
  EXPECT_LT(c.min_clearance_m({{10, 10, 2}, {30, 10, 2}}), 0.0);
}

TEST(Clearance, NoObstaclesIsInfinitelyClear) {
  const world::ClearanceChecker c(test::flat_mission().world, 0.5);
  EXPECT_TRUE(c.collision_free({{0, 0, 1}, {5, 5, 1}}));
  EXPECT_TRUE(std::isinf(c.min_clearance_m({{0, 0, 1}, {5, 5, 1}})));
}

// Issue 9: the clearance cannot abort, on any segment, and is exact.
#include <fcl/narrowphase/distance.h>

#include <random>

namespace {

// How many random segments: 10^7 in a Release build; a sanitizer build
// (10-50x slower) checks 2x10^5 of the same stream.
#ifdef UAVPLAN_SANITIZED_BUILD
constexpr long kRandomSegments = 200'000;
#else
constexpr long kRandomSegments = 10'000'000;
#endif

world::Cylinder cylinder(double x, double y, double r, double base, double height) {
  world::Cylinder c;
  c.id = "k";
  c.center = {x, y};
  c.radius = r;
  c.base_z = base;
  c.height = height;
  return c;
}

// The independent computation: the signed distance sampled at M points of
// the segment. It is 1-Lipschitz, so the true minimum lies within L / (2M)
// below the sampled one, and never above it.
std::pair<double, double> sampled_bounds(const world::Cylinder& c, const Vec3& a, const Vec3& b, int m) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= m; ++i) best = std::min(best, world::signed_distance(c, a + (double(i) / m) * (b - a)));
  return {best - (b - a).norm() / (2.0 * m), best};
}

}  // namespace

TEST(Clearance, RandomSegmentsMatchAnIndependentBoundAndNeverAbort) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> unit(0, 1);
  const world::Cylinder c = cylinder(0, 0, 1.5, -1, 6);
  long checked = 0;
  for (long i = 0; i < kRandomSegments; ++i) {
    // Mostly near the cylinder, with degenerate cases mixed in: zero length,
    // vertical, horizontal at the top, and far-away huge coordinates.
    const double scale = (i % 1000 == 0) ? 1e5 : 6.0;
    Vec3 a(scale * (2 * unit(rng) - 1), scale * (2 * unit(rng) - 1), scale * (2 * unit(rng) - 1) + 2);
    Vec3 b(scale * (2 * unit(rng) - 1), scale * (2 * unit(rng) - 1), scale * (2 * unit(rng) - 1) + 2);
    switch (i % 7) {
      case 0:
        b = a;
        break;
      case 1:
        b.x() = a.x(), b.y() = a.y();
        break;
      case 2:
        a.z() = b.z() = c.top_z();
        break;
      default:
        break;
    }
    const double d = world::segment_signed_distance(c, a, b);
    ASSERT_TRUE(std::isfinite(d));
    if (i % 97 == 0) {  // the bound on a share of them keeps the test at seconds
      const auto [lo, hi] = sampled_bounds(c, a, b, 64);
      ASSERT_LE(d, hi + 1e-9 * std::max(1.0, std::abs(hi))) << i;
      ASSERT_GE(d, lo - 1e-9 * std::max(1.0, std::abs(lo))) << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, kRandomSegments / 100);
}

TEST(Clearance, TheSegmentThatAbortedFclIsAnsweredExactly) {
  // examples/enu-field.yaml: this segment through the shed hit libccd's EPA assertion.
  const auto m = mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/enu-field.yaml");
  const world::ClearanceChecker checker(m.world, m.vehicle.safety_radius_m);
  const Path p{{37.75565993237466, 13.507791573546339, 2}, {38.387317093559176, 9.9074728619706, 2}};
  EXPECT_FALSE(checker.collision_free(p));
  EXPECT_LT(checker.min_clearance_m(p), 0);
}

TEST(Clearance, AgreesWithFclWhereFclIsSafe) {
  // FCL's GJK distance (no EPA) on pairs that do not touch: the cross-check.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-8, 8);
  const world::Cylinder c = cylinder(0, 0, 1.0, 0, 5);
  const double r_safe = 0.5;
  const auto cyl = std::make_shared<fcl::Cylinderd>(c.radius, c.height);
  fcl::Transform3d cyl_pose = fcl::Transform3d::Identity();
  cyl_pose.translation() = Vec3(0, 0, 2.5);
  int compared = 0;
  for (int i = 0; i < 20000 && compared < 3000; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng) + 2), b(u(rng), u(rng), u(rng) + 2);
    const double ours = world::segment_signed_distance(c, a, b) - r_safe;
    if (ours < 0.05 || (b - a).norm() < 1e-3) continue;
    const auto capsule = std::make_shared<fcl::Capsuled>(r_safe, (b - a).norm());
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = 0.5 * (a + b);
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), (b - a).normalized()).toRotationMatrix();
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(capsule.get(), pose, cyl.get(), cyl_pose, request, result);
    EXPECT_NEAR(result.min_distance, ours, 2e-3) << i;  // GJK's own tolerance
    ++compared;
  }
  EXPECT_GT(compared, 1000);
}
