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

#include "clearance_segments.hpp"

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
  const world::Cylinder c = cylinder(0, 0, 1.5, -1, 6);
  test::ClearanceSegments segments(c.top_z());
  Vec3 a, b;
  long checked = 0;
  for (long i = 0; i < kRandomSegments; ++i) {
    segments.next(i, a, b);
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

// Issue 18: the world model's clearance service answers with FCL (its own
// GJK, unsigned, over a broadphase tree), cross-checked against the closed form.
#include "uavplan/world/fcl_clearance.hpp"

namespace {

world::World random_forest(std::mt19937_64& rng, int trees) {
  std::uniform_real_distribution<double> x(0, 60), r(0.3, 2.5), base(-1, 1), h(1, 12);
  world::World w = test::flat_mission().world;
  w.obstacles.clear();
  for (int k = 0; k < trees; ++k) w.obstacles.push_back(cylinder(x(rng), x(rng), r(rng), base(rng), h(rng)));
  return w;
}

}  // namespace

TEST(FclClearance, AgreesWithTheClosedFormOnRandomPathsInRandomForests) {
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> x(-5, 65), z(-1, 14);
  long touching = 0, clear = 0;
#ifdef UAVPLAN_SANITIZED_BUILD
  constexpr int kForests = 4;  // 10-50x slower: the first four of the same stream
#else
  constexpr int kForests = 20;
#endif
  for (int forest = 0; forest < kForests; ++forest) {
    const world::World w = random_forest(rng, 5 + 10 * forest);
    for (const double r_safe : {0.0, 0.5, 1.5}) {
      const world::ClearanceChecker exact(w, r_safe);
      const world::FclClearance fcl(w, r_safe);
      for (int i = 0; i < 100; ++i) {
        Path path;
        for (int p = 0; p < 2 + i % 6; ++p) path.emplace_back(x(rng), x(rng), z(rng));
        if (i % 10 == 0) path.push_back(path.back());  // a zero-length segment
        const auto checked = world::cross_checked(fcl, exact, path);
        ASSERT_TRUE(checked.agree) << "forest " << forest << ", r_safe " << r_safe << ", path " << i << ": "
                                   << checked.disagreement;
        ASSERT_EQ(checked.collision_free, exact.collision_free(path));
        ++(checked.collision_free ? clear : touching);
      }
    }
  }
  // Both verdicts are exercised, or agreement would prove nothing.
  EXPECT_GT(touching, 25 * kForests);
  EXPECT_GT(clear, 25 * kForests);
}

TEST(FclClearance, AnswersTheSegmentThatAbortedLibccd) {
  const auto m = mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/enu-field.yaml");
  const Path p{{37.75565993237466, 13.507791573546339, 2}, {38.387317093559176, 9.9074728619706, 2}};
  const auto checked = world::cross_checked(world::FclClearance(m.world, m.vehicle.safety_radius_m),
                                            world::ClearanceChecker(m.world, m.vehicle.safety_radius_m), p);
  EXPECT_TRUE(checked.agree) << checked.disagreement;
  EXPECT_FALSE(checked.collision_free);
  EXPECT_LT(checked.min_clearance_m, 0);  // the depth comes from the closed form
}

TEST(FclClearance, ADisagreementIsSaidAndAnsweredCautiously) {
  // FCL is given a world without the pole: it says clear, the closed form
  // says the path touches. The answer is "touches", and the message says both.
  const world::World with_pole = one_pole();
  world::World without = with_pole;
  without.obstacles.clear();
  const Path through{{10, 10, 2}, {30, 10, 2}};
  const auto checked =
      world::cross_checked(world::FclClearance(without, 0.5), world::ClearanceChecker(with_pole, 0.5), through);
  EXPECT_FALSE(checked.agree);
  EXPECT_FALSE(checked.collision_free);
  EXPECT_LT(checked.min_clearance_m, 0);
  EXPECT_NE(checked.disagreement.find("FCL says the path is clear"), std::string::npos) << checked.disagreement;
  // And a gap that differs: a pole 1 m further out for FCL.
  world::World moved = with_pole;
  moved.obstacles[0].center.y() -= 1.0;
  const Path beside{{10, 13, 2}, {30, 13, 2}};
  const auto gap =
      world::cross_checked(world::FclClearance(moved, 0.5), world::ClearanceChecker(with_pole, 0.5), beside);
  EXPECT_FALSE(gap.agree);
  EXPECT_NEAR(gap.min_clearance_m, 1.5, 1e-3);  // the smaller of 2.5 (FCL) and 1.5
  EXPECT_NE(gap.disagreement.find("FCL gives a clearance of"), std::string::npos) << gap.disagreement;
}

TEST(FclClearance, NoObstaclesIsInfinitelyClear) {
  const world::World w = test::flat_mission().world;
  const auto a = world::FclClearance(w, 0.5).query({{0, 0, 1}, {5, 5, 1}});
  EXPECT_TRUE(a.collision_free);
  EXPECT_TRUE(std::isinf(a.min_gap_m));
}

TEST(Clearance, TheNearestTreeCountsWhenAFartherOneIsFoundFirst) {
  // The first search band (5 m beyond r + r_safe around each segment's box)
  // holds only tree A, 13.14 m away; the nearest, tree B (5.5 m), lies just
  // outside it. Clearances by hand (r_safe = 0, r = 1):
  //   A (30, 10) from the diagonal (0, 0) -> (40, 40): 20 / sqrt(2) - 1;
  //   B (47.5, 40) from the end (41, 40): 6.5 - 1 = 5.5.
  world::World w = test::flat_mission().world;
  w.obstacles = {cylinder(30, 10, 1.0, 0, 5), cylinder(47.5, 40, 1.0, 0, 5)};
  const world::ClearanceChecker c(w, 0.0);
  const Path p{{0, 0, 2}, {40, 40, 2}, {41, 40, 2}};
  EXPECT_NEAR(c.min_clearance_m(p), 5.5, 1e-9);
  EXPECT_EQ(c.closest_approach(p)->obstacle, 1u);
  // Without the last segment, B is 7.5 - 1 from (40, 40); without B, A counts.
  EXPECT_NEAR(c.min_clearance_m({{0, 0, 2}, {40, 40, 2}}), 6.5, 1e-9);
  w.obstacles.pop_back();
  EXPECT_NEAR(world::ClearanceChecker(w, 0.0).min_clearance_m(p), 20 / std::sqrt(2.0) - 1, 1e-9);
}
