// cost-model.md section 7 and the polygon geometry behind inside_area.
#include <gtest/gtest.h>

#include "mission_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/cost/flight_checks.hpp"
#include "uavplan/geometry/polygon.hpp"

using namespace uavplan;

TEST(Polygon, SegmentInsideIsExactAtAReflexCorner) {
  // An L-shaped field: the segment between the arms' ends crosses the notch.
  const geometry::Polygon l{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}};
  EXPECT_TRUE(geometry::segment_inside(l, {1, 1}, {9, 1}));
  EXPECT_FALSE(geometry::segment_inside(l, {9, 3}, {3, 9}));
  EXPECT_TRUE(geometry::segment_inside(l, {4, 4}, {1, 9}));   // from the reflex corner, inward
  EXPECT_TRUE(geometry::segment_inside(l, {0, 0}, {10, 0}));  // along an edge
  EXPECT_NEAR(geometry::distance_outside(l, {7, 7}), 3.0, 1e-12);
}

TEST(Polygon, SimplePolygonProblems) {
  EXPECT_FALSE(geometry::simple_polygon_problem({{0, 0}, {1, 0}, {0, 1}}));
  EXPECT_TRUE(geometry::simple_polygon_problem({{0, 0}, {1, 1}, {2, 2}}));
  EXPECT_TRUE(geometry::simple_polygon_problem({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));
  EXPECT_TRUE(geometry::simple_polygon_problem({{0, 0}, {1, 0}}));
}

TEST(FlightChecks, UndergroundOutOfBandAndOutsideAreReportedWithWhere) {
  auto m = test::flat_mission();
  const auto checks = cost::check_flight(m, {{2, 2, 2}, {20, 2, -1}, {38, 28, 2}});
  EXPECT_FALSE(checks.above_terrain);
  EXPECT_FALSE(checks.within_band);
  EXPECT_TRUE(checks.inside_area);
  ASSERT_EQ(checks.violations.size(), 2u);  // one per failed check
  for (const auto& v : checks.violations) {
    EXPECT_EQ(v.segment, 0u);
    EXPECT_GT(v.by_m, 0);
  }

  const auto outside = cost::check_flight(m, {{2, 2, 2}, {20, -3, 2}, {38, 28, 2}});
  EXPECT_FALSE(outside.inside_area);
  EXPECT_TRUE(outside.within_band);
}

TEST(FlightChecks, BandIsCheckedBetweenTheMonitoringPoints) {
  // A hump between two samples of Eq. 14 (S = 4) is caught at 0.25 m.
  auto m = test::flat_mission();
  m.planner.task_samples_per_segment = 1;
  const cost::CostModel cost(m);
  const Path p{{2, 2, 2}, {20, 2, 4.2}, {38, 2, 2}};
  const auto b = cost.breakdown(p);
  EXPECT_FALSE(b.within_band);
  EXPECT_FALSE(b.flyable);
  EXPECT_TRUE(b.feasible);  // the paper's meaning: the task cost is finite
}

TEST(FlightChecks, FlyableNeedsEveryCheck) {
  auto m = test::flat_mission();
  test::add_cylinder(m, 20, 15, 1, 6);
  const cost::CostModel cost(m);
  const auto good = cost.breakdown({{2, 2, 2}, {20, 5, 2}, {38, 28, 2}});
  EXPECT_TRUE(good.flyable);
  EXPECT_NEAR(good.flight_time_s, good.length_m / m.vehicle.cruise_speed_mps, 1e-12);
  EXPECT_NEAR(good.battery_percent, 100 * good.energy_J / m.vehicle.energy.e_max_j, 1e-12);
  const auto through = cost.breakdown({{2, 2, 2}, {20, 15, 2}, {38, 28, 2}});
  EXPECT_FALSE(through.collision_free);
  EXPECT_FALSE(through.flyable);
  EXPECT_LT(through.min_clearance_m, 0);
}
