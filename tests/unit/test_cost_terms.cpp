// Each cost term against values worked out by hand (cost-model.md 1-3, 5).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mission_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"

using namespace uavplan;

namespace {

// One obstacle at (20, 10), r = 1.5, h = 6, so R = 2 with r_safe = 0.5 and
// the segment cost is clipped at z = 6.5.
mission::Mission one_tree() {
  auto m = test::flat_mission();
  test::add_cylinder(m, 20, 10, 1.5, 6);
  return m;
}

double seg_cost(const cost::CostModel& c, Vec3 a, Vec3 b) { return c.segment_obstacle_cost(a, b, 0); }

}  // namespace

TEST(RangeTerm, SumsThreeDimensionalSegmentLengths) {
  auto m = test::flat_mission();
  m.vehicle.autopilot = mission::Autopilot::trapezoid;  // 4c: the polyline is what is flown
  m.weights.range = 2;
  const cost::CostModel c(m);
  const Path p{{0, 0, 1}, {3, 4, 1}, {3, 4, 13}};
  EXPECT_DOUBLE_EQ(c.length_m(p.data(), p.size()), 17.0);
  EXPECT_DOUBLE_EQ(c.breakdown(p).J_range, 34.0);
}

TEST(RangeTerm, IsTheFlownLengthAsArduCopterFliesIt) {
  auto m = test::flat_mission();
  m.weights.range = 2;
  const cost::CostModel c(m);
  // A right angle after 20 m: the blend cuts it, so the track is shorter.
  const Path p{{2, 2, 2}, {22, 2, 2}, {22, 22, 2}};
  const auto b = c.breakdown(p);
  const auto flown = c.flown(p);
  ASSERT_TRUE(flown.has_value());
  double by_hand = 0;
  for (std::size_t i = 0; i + 1 < flown->track.size(); ++i) by_hand += (flown->track[i + 1] - flown->track[i]).norm();
  EXPECT_NEAR(b.length_m, by_hand, 1e-9);
  EXPECT_DOUBLE_EQ(b.J_range, 2 * b.length_m);
  EXPECT_LT(b.length_m, 40.0 - 0.5);  // the cut saves at least half a metre
  EXPECT_GT(b.length_m, 40.0 - 4.0);  // but stays within WPNAV_RADIUS of the corner
  EXPECT_EQ(b.autopilot, mission::Autopilot::arducopter);
}

TEST(SafetyTerm, ThroughTheCentreIsRadiusTimesChord) {
  const cost::CostModel c(one_tree());
  // d = 0 <= l = 4 (the full diameter): R * l = 2 * 4.
  EXPECT_DOUBLE_EQ(seg_cost(c, {10, 10, 2}, {30, 10, 2}), 8.0);
}

TEST(SafetyTerm, ChordLongerThanDistanceGivesRadiusTimesChord) {
  const cost::CostModel c(one_tree());
  // Line y = 11: d = 1, half chord sqrt(4 - 1), l = 2 sqrt(3) > d.
  EXPECT_NEAR(seg_cost(c, {10, 11, 2}, {30, 11, 2}), 2 * 2 * std::sqrt(3.0), 1e-12);
}

TEST(SafetyTerm, ChordShorterThanDistanceDividesByDistance) {
  const cost::CostModel c(one_tree());
  // Line y = 11.9: d = 1.9, l = 2 sqrt(4 - 3.61) = 2 sqrt(0.39) < d: R l / d.
  const double l = 2 * std::sqrt(0.39);
  EXPECT_NEAR(seg_cost(c, {10, 11.9, 2}, {30, 11.9, 2}), 2 * l / 1.9, 1e-12);
}

TEST(SafetyTerm, AtOrBeyondTheEffectiveRadiusIsFree) {
  const cost::CostModel c(one_tree());
  EXPECT_EQ(seg_cost(c, {10, 12, 2}, {30, 12, 2}), 0.0);  // d == R
  EXPECT_EQ(seg_cost(c, {10, 15, 2}, {30, 15, 2}), 0.0);
}

TEST(SafetyTerm, SegmentEndingInsideTheDiskCountsOnlyTheInsidePart) {
  const cost::CostModel c(one_tree());
  // Ends at the centre: d = 0, l = R = 2.
  EXPECT_DOUBLE_EQ(seg_cost(c, {10, 10, 2}, {20, 10, 2}), 4.0);
}

TEST(SafetyTerm, SegmentAboveTheTopPlusSafetyRadiusIsFree) {
  const cost::CostModel c(one_tree());
  EXPECT_EQ(seg_cost(c, {10, 10, 6.5}, {30, 10, 6.5}), 0.0);  // exactly at top + r_safe
  EXPECT_EQ(seg_cost(c, {10, 10, 9}, {30, 10, 7}), 0.0);
}

TEST(SafetyTerm, ClimbingSegmentIsClippedAtTopPlusSafetyRadius) {
  const cost::CostModel c(one_tree());
  // z from 2.5 at x = 16 to 10.5 at x = 24: z < 6.5 for x < 20, so the kept
  // part ends at the centre: d = 0, l = 2.
  EXPECT_NEAR(seg_cost(c, {16, 10, 2.5}, {24, 10, 10.5}), 4.0, 1e-12);
  // Descending the other way round keeps the far half.
  EXPECT_NEAR(seg_cost(c, {16, 10, 10.5}, {24, 10, 2.5}), 4.0, 1e-12);
}

TEST(SafetyTerm, ZeroLengthAndVerticalSegmentsCostNothing) {
  const cost::CostModel c(one_tree());
  EXPECT_EQ(seg_cost(c, {20, 10, 2}, {20, 10, 2}), 0.0);  // a point: l = 0
  EXPECT_EQ(seg_cost(c, {20, 10, 1}, {20, 10, 5}), 0.0);  // projects to a point
}

TEST(SafetyTerm, WeightedBySeverityAndPenalty) {
  auto m = test::flat_mission();
  test::add_cylinder(m, 20, 10, 1.5, 6, 3.0);
  m.weights.safe = 10;
  const cost::CostModel c(m);
  const Path p{{10, 10, 2}, {30, 10, 2}};
  EXPECT_DOUBLE_EQ(c.safety(p.data(), p.size()), 10 * 3 * 8.0);
}

// safety() narrows each segment to a few candidate obstacles (x index,
// the part below the highest clip, four-lane filter); the answer must be the
// spec's plain double sum over every obstacle, candidates or not.
TEST(SafetyTerm, EqualsTheSumOverEveryObstacleOnRandomAndGrazingPaths) {
  auto m = test::flat_mission();
  m.weights.safe = 10;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 150; ++k) {
    // Columns of equal x (orchard rows), duplicates, and scattered trees.
    const double x = k % 3 == 0 ? 5.0 * static_cast<double>(k % 7) : 40 * u(rng);
    const double y = k % 11 == 0 ? 15.0 : 30 * u(rng);
    test::add_cylinder(m, x, y, 0.2 + 1.5 * u(rng), 1 + 9 * u(rng), 1 + u(rng));
  }
  const cost::CostModel c(m);
  const auto& trees = m.world.obstacles;
  const auto reference = [&](const Path& p) {
    double sum = 0;
    for (std::size_t j = 0; j + 1 < p.size(); ++j)
      for (std::size_t k = 0; k < trees.size(); ++k)
        sum += trees[k].severity * c.segment_obstacle_cost(p[j], p[j + 1], k);
    return m.weights.safe * sum;
  };
  int charged = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Path p;
    if (trial % 3 == 0) {
      // Grazing: along a tree's effective circle, a hair inside or outside,
      // climbing through its clip height.
      const auto& t = trees[static_cast<std::size_t>(trial) % trees.size()];
      const double offset = t.radius + m.vehicle.safety_radius_m + (trial % 2 == 0 ? -1e-7 : 1e-7);
      const double top = t.top_z() + m.vehicle.safety_radius_m;
      p = {{t.center.x() - 5, t.center.y() + offset, top - 2}, {t.center.x() + 5, t.center.y() + offset, top + 2}};
    } else {
      for (int i = 0; i < 2 + trial % 9; ++i) p.emplace_back(40 * u(rng), 30 * u(rng), 14 * u(rng) - 1);
    }
    const double expected = reference(p);
    charged += expected > 0;
    ASSERT_NEAR(c.safety(p.data(), p.size()), expected, 1e-12 * (1 + expected)) << "trial " << trial;
  }
  EXPECT_GT(charged, 1000);  // the paths do hit trees
}

TEST(TaskTerm, EveryBranchOfEquation14) {
  auto m = test::flat_mission();  // band [0.5, 4], p_task 10, S = 4
  m.weights.task = 1;
  const cost::CostModel c(m);
  auto task_of = [&](double z) {
    const Path p{{0, 0, z}, {4, 0, z}};  // 4 samples + goal, all at z
    return c.task(p.data(), p.size());
  };
  EXPECT_DOUBLE_EQ(task_of(2.0), 0.0);        // in band
  EXPECT_DOUBLE_EQ(task_of(4.0), 0.0);        // on z_max
  EXPECT_DOUBLE_EQ(task_of(0.5), 0.0);        // on z_min
  EXPECT_DOUBLE_EQ(task_of(5.0), 5 * 1.0);    // above: h - z_max
  EXPECT_DOUBLE_EQ(task_of(0.25), 5 * 0.25);  // 0 < h < z_min: z_min - h
  EXPECT_TRUE(std::isinf(task_of(0.0)));      // on the ground
  EXPECT_TRUE(std::isinf(task_of(-1.0)));     // below it
}

TEST(TaskTerm, SamplesAtQuartersOfEachSegmentPlusTheGoal) {
  auto m = test::flat_mission();
  m.weights.task = 1;
  const cost::CostModel c(m);
  // z from 4 to 8: samples at 4, 5, 6, 7 and the goal at 8: 0 + 1 + 2 + 3 + 4.
  const Path p{{0, 0, 4}, {8, 0, 8}};
  EXPECT_DOUBLE_EQ(c.task(p.data(), p.size()), 10.0);
}

TEST(TaskTerm, FollowsTheTerrain) {
  auto m = test::flat_mission();
  m.world.terrain = world::Terrain::flat(10);
  m.weights.task = 1;
  const cost::CostModel c(m);
  const Path p{{0, 0, 12}, {4, 0, 12}};
  EXPECT_DOUBLE_EQ(c.task(p.data(), p.size()), 0.0);
  const Path under{{0, 0, 9}, {4, 0, 9}};
  EXPECT_TRUE(std::isinf(c.task(under.data(), under.size())));
}

TEST(TotalCost, IsTheWeightedSumAndInfeasibleWhenAnyConstraintFails) {
  const auto m = one_tree();
  const cost::CostModel c(m);
  const Path clear{{2, 2, 2}, {38, 2, 2}, {38, 28, 2}};
  const auto b = c.breakdown(clear);
  EXPECT_DOUBLE_EQ(b.J_total, b.J_range + b.J_safe + b.J_task + 1000 * b.J_energy);
  EXPECT_TRUE(b.feasible);
  EXPECT_TRUE(b.collision_free);
  const Path through{{2, 10, 2}, {38, 10, 2}};
  EXPECT_FALSE(c.breakdown(through).feasible);
  EXPECT_FALSE(c.breakdown(through).collision_free);
}

TEST(TotalCost, EnergyIgnoredDropsTheEnergyTermButReportsIt) {
  const auto m = one_tree();
  const cost::CostModel ignored(m, 0.0);
  const Path p{{2, 2, 2}, {38, 2, 2}};
  const auto b = ignored.breakdown(p);
  EXPECT_DOUBLE_EQ(b.J_total, b.J_range);
  EXPECT_GT(b.energy_J, 0);
}
