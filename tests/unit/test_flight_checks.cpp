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
  // A hump between two samples of Eq. 14 (S = 4) is caught at 0.25 m (on
  // the polyline: ArduCopter's blend would round the hump's top off).
  auto m = test::flat_mission();
  m.vehicle.autopilot = mission::Autopilot::trapezoid;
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
  m.vehicle.autopilot = mission::Autopilot::trapezoid;  // 4c's profile: its time bounds below
  test::add_cylinder(m, 20, 15, 1, 6);
  const cost::CostModel cost(m);
  const Path clear{{2, 2, 2}, {20, 5, 2}, {38, 28, 2}};
  const auto good = cost.breakdown(clear);
  EXPECT_TRUE(good.flyable);
  EXPECT_TRUE(good.within_limits);
  EXPECT_TRUE(good.within_battery);
  // The profile ramps up from rest, slows at the corner and stops at the goal:
  // longer than at the cruise speed all the way, by less than three full ramps.
  const double v = m.vehicle.cruise_speed_mps, a = m.vehicle.accel_max_mps2;
  EXPECT_GT(good.flight_time_s, good.length_m / v);
  EXPECT_LT(good.flight_time_s, good.length_m / v + 3 * v / a);
  EXPECT_NEAR(good.battery_percent, 100 * good.energy_J / m.vehicle.energy.e_max_j, 1e-12);
  auto paper = m;
  paper.vehicle.energy.model = mission::EnergyModelKind::paper;
  EXPECT_NEAR(cost::CostModel(paper).breakdown(clear).flight_time_s, good.length_m / v, 1e-12);
  // A battery the flight does not leave the reserve of; an airspeed over the limit.
  auto small = m;
  small.vehicle.energy.e_max_j = good.energy_J / 0.85;  // 15 % left, under the 20 % reserve
  const auto drained = cost::CostModel(small).breakdown(clear);
  EXPECT_FALSE(drained.within_battery);
  EXPECT_FALSE(drained.flyable);
  EXPECT_TRUE(drained.feasible);
  auto windy = m;
  windy.wind = {13, 45};  // from the north-east, against the path
  const auto fast = cost::CostModel(windy).breakdown(clear);
  EXPECT_FALSE(fast.within_limits);  // 3 m/s over the ground into 13 m/s: 16 m/s airspeed
  EXPECT_GT(fast.max_airspeed_mps, 15);
  EXPECT_FALSE(fast.flyable);
  const auto through = cost.breakdown({{2, 2, 2}, {20, 15, 2}, {38, 28, 2}});
  EXPECT_FALSE(through.collision_free);
  EXPECT_FALSE(through.flyable);
  EXPECT_LT(through.min_clearance_m, 0);
}

TEST(FlightChecks, EachFailedCheckReportsItsWorstSample) {
  // A path that leaves the band by a little at once and by 6 m at W1: the
  // report must name the 6 m (an operator fixes what is worst), at W1.
  auto m = test::flat_mission();  // band [0.5, 4]
  const Path p{{2, 2, 4.05}, {20, 2, 10}, {38, 28, 2}};
  const auto checks = cost::check_flight(m, p);
  ASSERT_EQ(checks.violations.size(), 1u);
  const auto& v = checks.violations.front();
  EXPECT_EQ(v.check, "within_band");
  EXPECT_NEAR(v.by_m, 6.0, 1e-9);
  EXPECT_NEAR((v.where - Vec3(20, 2, 10)).norm(), 0, 1e-9);
  EXPECT_NE(v.detail.find("6.00 m above z_max"), std::string::npos) << v.detail;

  // Outside the area: the farthest point, not the first one found.
  const auto out = cost::check_flight(m, {{2, 2, 2}, {20, -3, 2}, {38, 28, 2}});
  ASSERT_FALSE(out.inside_area);
  for (const auto& w : out.violations)
    if (w.check == "inside_area") {
      EXPECT_NEAR(w.by_m, 3.0, 1e-9);
    }
}

// The reserve is what is left on landing: under ArduCopter the file's
// TAKEOFF and LAND draw on the battery too (a newcomer's plan was flyable
// with 2.9 % left at landing against a 20 % reserve). 4c's profile keeps
// cost-model.md 7's rule, the path alone, for the vectors.
TEST(FlightChecks, UnderArduCopterTheBatteryCountsTakeoffAndLanding) {
  auto m = test::flat_mission();
  m.vehicle.autopilot = mission::Autopilot::arducopter;
  const Path clear{{2, 2, 2}, {20, 5, 2}, {38, 28, 2}};
  const auto full = cost::CostModel(m).breakdown(clear);
  ASSERT_TRUE(full.within_battery);
  ASSERT_GT(full.takeoff_landing_J, 0);
  // A battery whose reserve the path alone leaves, but not with TAKEOFF and LAND.
  auto small = m;
  small.vehicle.energy.e_max_j = (full.energy_J + 0.5 * full.takeoff_landing_J) / (1 - small.vehicle.energy.reserve);
  const auto tight = cost::CostModel(small).breakdown(clear);
  EXPECT_NEAR(tight.energy_J, full.energy_J, 1e-9 * full.energy_J);
  EXPECT_FALSE(tight.within_battery);
  EXPECT_FALSE(tight.flyable);
  auto trapezoid = small;
  trapezoid.vehicle.autopilot = mission::Autopilot::trapezoid;
  const auto path_alone = cost::CostModel(trapezoid).breakdown(clear);
  EXPECT_EQ(path_alone.takeoff_landing_J, 0);
  EXPECT_EQ(path_alone.within_battery,
            path_alone.energy_J <= (1 - trapezoid.vehicle.energy.reserve) * trapezoid.vehicle.energy.e_max_j);
}
