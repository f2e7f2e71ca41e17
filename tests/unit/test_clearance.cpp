// The exact FCL clearance of cost-model.md section 6.
#include <gtest/gtest.h>

#include "mission_fixture.hpp"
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
