// What a plan is checked against before it is used: waypoint acceptance,
// the landing check of a path from elsewhere, the planning margin and the
// prepared swarm plan.
#include <gtest/gtest.h>

#include <cstdio>

#include <chrono>
#include <cmath>

#include "mission_fixture.hpp"
#include "planning_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/landing_check.hpp"
#include "uavplan/planning/path_problem.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/planning/selection.hpp"
#include "uavplan/planning/swarm_plan.hpp"
#include "uavplan/planning/waypoint_acceptance.hpp"

using namespace uavplan;
using planning_fixture::flown_length;
using planning_fixture::orchard;

TEST(WaypointAcceptance, MergesWhatTheAutopilotPassesAsReached) {
  const Path p{{0, 0, 2}, {10, 0, 2}, {10.5, 0.5, 2}, {20, 0, 2}, {29, 0, 2}, {30, 0, 2}};
  // {10.5,...} is 0.71 m from the kept {10,...}; {29,...} is 1 m from the goal.
  const auto earlier = planning::merge_within_acceptance(p, 2.0);
  EXPECT_EQ(earlier.merged, 2);
  EXPECT_EQ(earlier.path, (Path{{0, 0, 2}, {10, 0, 2}, {20, 0, 2}, {30, 0, 2}}));
  const auto later = planning::merge_within_acceptance(p, 2.0, planning::KeepWaypoint::later);
  EXPECT_EQ(later.merged, 2);
  EXPECT_EQ(later.path, (Path{{0, 0, 2}, {10.5, 0.5, 2}, {20, 0, 2}, {30, 0, 2}}));
  EXPECT_EQ(planning::merge_within_acceptance(p, 0.0).path, p);  // acceptance_radius_m: 0 merges nothing
  const Path two{{0, 0, 2}, {0.1, 0, 2}};
  EXPECT_EQ(planning::merge_within_acceptance(two, 2.0).path, two);  // start and goal always stay
}

TEST(WaypointAcceptance, APlanForAnAcceptanceRadiusHasNoTwoWaypointsInsideIt) {
  auto m = orchard();
  m.vehicle.acceptance_radius_m = 2;  // PX4: a waypoint inside it is reached with the one before
  for (std::uint64_t seed : {1, 2}) {
    m.planner.seed = seed;
    const auto r = planning::plan_mission(m, {}, {});
    EXPECT_TRUE(r.cost.collision_free) << "seed " << seed;
    EXPECT_EQ(r.merged_waypoints, 12 - static_cast<int>(r.path.size()));
    for (std::size_t j = 0; j + 1 < r.path.size(); ++j)
      EXPECT_GE((r.path[j + 1] - r.path[j]).norm(), 2.0) << "seed " << seed << " segment " << j;
  }
}

TEST(WaypointAcceptance, TheSwarmScoresThePathAsFlown) {
  auto m = orchard();
  m.vehicle.acceptance_radius_m = 2;  // as PX4 with NAV_ACC_RAD 2 m
  const cost::CostModel cost(m);
  const planning::PathProblem problem(m, cost, 2);
  // Two waypoints 1 cm apart score as the one the autopilot flies to.
  const Vec3 a(30, 20, 3);
  const std::vector<double> x{a.x(), a.y(), a.z(), a.x() + 0.01, a.y(), a.z()};
  const Path flown{m.start, a, m.goal};
  EXPECT_DOUBLE_EQ(problem.evaluate(x.data()), cost.objective(flown.data(), flown.size()));
  m.vehicle.acceptance_radius_m = 0;  // ArduCopter, the default: the 1 cm segment is scored as it is
  const planning::PathProblem exact(m, cost, 2);
  const Path all{m.start, a, a + Vec3(0.01, 0, 0), m.goal};
  EXPECT_DOUBLE_EQ(exact.evaluate(x.data()), cost.objective(all.data(), all.size()));
}

// Rule 4: a path from another process is scored here, and the sender's
// verdict counts for nothing. Each case is one way a sender can lie.
TEST(LandingCheck, AForgedFlyableVerdictIsReplacedByThisProcesssOwn) {
  auto m = test::flat_mission();
  test::add_cylinder(m, 20, 15, 2, 10);  // on the straight line from start to goal
  planning::PlanResult forged;
  forged.path = {m.start, m.goal};
  forged.cost.flyable = forged.cost.feasible = forged.cost.collision_free = true;
  const auto check = planning::recheck_landed(m, forged);
  EXPECT_TRUE(check.claimed_flyable);
  EXPECT_FALSE(check.flyable);
  EXPECT_FALSE(forged.cost.flyable);
  EXPECT_FALSE(forged.cost.collision_free);
  EXPECT_NE(check.disagreement.find("sent as flyable"), std::string::npos) << check.disagreement;
  EXPECT_TRUE(check.scored_as_sent);  // a flight check fails: the client names it
}

TEST(LandingCheck, AnHonestVerdictHolds) {
  auto m = test::flat_mission();
  planning::PlanResult honest;
  honest.path = {m.start, {20, 15, 2}, m.goal};
  honest.cost.flyable = true;
  const auto check = planning::recheck_landed(m, honest);
  EXPECT_TRUE(check.flyable);
  EXPECT_TRUE(check.disagreement.empty()) << check.disagreement;
  // The figures are this process's: the flown length, not the sender's 0;
  // ArduCopter cuts the one corner, so less than the polyline's.
  EXPECT_NEAR(honest.cost.length_m, flown_length(m, honest.path), 1e-9);
  EXPECT_LT(honest.cost.length_m, 2 * std::hypot(18.0, 13.0));
  EXPECT_GT(honest.cost.length_m, 2 * std::hypot(18.0, 13.0) - 0.5);
}

TEST(LandingCheck, APathThatIsNotTheMissionsIsNotFlyable) {
  auto m = test::flat_mission();
  planning::PlanResult moved;
  moved.path = {m.start + Vec3(5, 0, 0), m.goal};
  moved.cost.flyable = true;
  auto check = planning::recheck_landed(m, moved);
  EXPECT_FALSE(check.flyable);
  EXPECT_NE(check.disagreement.find("starts 5.000 m from the mission's start"), std::string::npos)
      << check.disagreement;
  EXPECT_FALSE(check.scored_as_sent);  // no flight check failed: the ends did

  planning::PlanResult wrong_goal;
  wrong_goal.path = {m.start, m.goal - Vec3(0, 1, 0)};
  check = planning::recheck_landed(m, wrong_goal);
  EXPECT_FALSE(wrong_goal.cost.flyable);
  EXPECT_NE(check.disagreement.find("ends 1.000 m from the mission's goal"), std::string::npos);
}

TEST(LandingCheck, MalformedPathsAndSpeedsAreRefusedNotScored) {
  auto m = test::flat_mission();
  for (const Path& path :
       {Path{}, Path{m.start}, Path{m.start, Vec3(NAN, 1, 1), m.goal}, Path{m.start, Vec3(1e300, 1, 1), m.goal}}) {
    planning::PlanResult r;
    r.path = path;
    r.cost.flyable = true;
    const auto check = planning::recheck_landed(m, r);
    EXPECT_FALSE(r.cost.flyable);
    EXPECT_FALSE(check.disagreement.empty());
    EXPECT_FALSE(check.scored_as_sent);
  }
  for (const std::vector<double>& speeds : {std::vector<double>{3}, std::vector<double>{3, NAN},
                                            std::vector<double>{3, -1}, std::vector<double>{3, 3, 3}}) {
    planning::PlanResult r;
    r.path = {m.start, {20, 15, 2}, m.goal};
    r.speeds = speeds;
    r.cost.flyable = true;
    const auto check = planning::recheck_landed(m, r);
    EXPECT_FALSE(r.cost.flyable) << speeds.size();
    EXPECT_FALSE(check.disagreement.empty());
    EXPECT_FALSE(check.scored_as_sent);
  }
}

// The planning margin is bought only where it is cheap (issue 15): at most
// kMarginRouteBudget on the shortest route.
namespace {

mission::Mission with_margin_asked(mission::Mission m) {
  m.planner.params["margin"] = 1;
  m.vehicle.warn_clearance_m = 1.0;
  return m;
}

// Two walls of touching trees across a 100 x 30 m field, each with a gap
// at the opposite side: the route zigzags through both gaps, and every
// metre of margin moves both wall ends and both gap sides.
mission::Mission two_gates() {
  auto m = test::flat_mission();
  m.world.area.x_max_m = 100;
  m.start = {3, 15, 2};
  m.goal = {97, 15, 2};
  for (double y = 0.5; y < 26; y += 1.5) test::add_cylinder(m, 35, y, 1.0, 8);  // gap at the top
  for (double y = 29.5; y > 4; y -= 1.5) test::add_cylinder(m, 65, y, 1.0, 8);  // gap at the bottom
  return m;
}

double shortest_route(const mission::Mission& m) { return planning::reference_routes(m).front().length_2d_m; }

}  // namespace

TEST(PlanningMargin, IsKeptWholeWhereItCostsLittle) {
  auto m = with_margin_asked(test::flat_mission());
  test::add_cylinder(m, 20, 12, 1.0, 8);  // beside the diagonal
  const auto searched = planning::searched_mission(m, true);
  EXPECT_DOUBLE_EQ(searched.margin_m, 1.0);
  EXPECT_DOUBLE_EQ(searched.mission.world.obstacles[0].radius, 2.0);
  ASSERT_FALSE(searched.routes.empty());
}

TEST(PlanningMargin, IsCutToTheBudgetWhereTheWholeMarginCostsMore) {
  const auto m = with_margin_asked(two_gates());
  const double hard = shortest_route(m);
  const auto searched = planning::searched_mission(m, true);
  // The whole metre would cost more than the budget here...
  auto whole = m;
  for (auto& tree : whole.world.obstacles) tree.radius += 1.0;
  ASSERT_GT(shortest_route(whole), (1 + planning::kMarginRouteBudget) * hard);
  // ... so less is kept: within the budget, and the widest so (to 1 cm).
  EXPECT_GT(searched.margin_m, 0.0);
  EXPECT_LT(searched.margin_m, 1.0);
  ASSERT_FALSE(searched.routes.empty());
  EXPECT_LE(searched.routes.front().length_2d_m, (1 + planning::kMarginRouteBudget) * hard);
  auto wider = m;
  for (auto& tree : wider.world.obstacles) tree.radius += searched.margin_m + 0.02;
  EXPECT_GT(shortest_route(wider), (1 + planning::kMarginRouteBudget) * hard);
  EXPECT_NEAR(searched.mission.world.obstacles[0].radius, 1.0 + searched.margin_m, 1e-12);
}

TEST(PlanningMargin, NoneAskedIsTheMissionItself) {
  auto m = two_gates();
  m.planner.params["margin"] = 0;
  const auto searched = planning::searched_mission(m, false);
  EXPECT_EQ(searched.margin_m, 0.0);
  EXPECT_EQ(searched.mission.world.obstacles[0].radius, 1.0);
  EXPECT_TRUE(searched.routes.empty());
}

// Issue 32: the routes are computed once per request (by the estimator) and
// a pool member rebuilds the plan from what the assignment carries: the
// margin kept and the seeding routes' polylines. Its search must be the one
// in-process planning runs, or the pool's result is another plan.
TEST(SwarmPlan, AMemberRebuildsThePreparedPlanWithoutComputingRoutes) {
  auto m = orchard();
  m.planner = planning::with_preset(m.planner, planning::kDefaultPreset, true);  // margin and seeds on
  m.planner.waypoints = 0;                                                       // auto
  const auto prepared = planning::prepare_swarm(m, false);
  ASSERT_GT(prepared.mission.planner.waypoints, 0);
  ASSERT_FALSE(prepared.seeds.empty());
  std::vector<planning::ReferenceRoute> wire;  // only the polylines cross DDS
  for (const auto& r : prepared.seeds) wire.push_back({0, r.polyline, true, 0});
  const auto rebuilt = planning::swarm_plan_from(prepared.mission, prepared.searched.margin_m, wire, false);
  const planning::SwarmSearch local(prepared), member(rebuilt);
  EXPECT_EQ(local.settings().seeds, member.settings().seeds);
  EXPECT_EQ(local.problem().lower(), member.problem().lower());
  EXPECT_EQ(local.problem().upper(), member.problem().upper());
  ASSERT_EQ(prepared.searched.mission.world.obstacles.size(), rebuilt.searched.mission.world.obstacles.size());
  for (std::size_t i = 0; i < rebuilt.searched.mission.world.obstacles.size(); ++i)
    EXPECT_EQ(prepared.searched.mission.world.obstacles[i].radius, rebuilt.searched.mission.world.obstacles[i].radius);
  const auto x = local.problem().initial_guess();
  EXPECT_EQ(local.problem().evaluate(x.data()), member.problem().evaluate(x.data()));
}

TEST(SwarmPlan, TheMarginFallbackIsOneRule) {
  auto m = orchard();
  m.planner = planning::with_preset(m.planner, planning::kDefaultPreset, true);
  const auto plan = planning::prepare_swarm(m, false);
  cost::CostBreakdown unflyable;
  unflyable.flyable = false;
  EXPECT_TRUE(planning::needs_hard_round(plan, unflyable));
  const auto hard = planning::hard_round(plan);
  EXPECT_EQ(hard.searched.margin_m, 0);
  EXPECT_EQ(planning::planning_margin_m(hard.mission), 0);
  // Without a margin asked for, there is no second round at all.
  EXPECT_FALSE(planning::needs_hard_round(hard, unflyable));
}

// Issue 29: a 2.5 km corridor of 4,000 trees needed more than the old 64
// waypoints, and its reference routes took all but one swarm of the 10 s
// deadline. Here an 800 m x 35 m stretch, 1,280 trees, on a 3 s deadline:
// the routes within their share of it, `auto` following the route past 64
// waypoints, the search given the rest, and the file flyable. (The full
// size is bench/bench_planning.cpp's plan_corridor.)

TEST(DropNeedlessWaypoints, AZigZagInTheOpenLosesTheWaypointsArduCopterSlowsAt) {
  auto m = orchard();
  m.world.obstacles.clear();  // an open field: the straight line is flyable
  m.planner.params["prune_waypoints"] = 1;
  const cost::CostModel cost(m);
  // A zig-zag of 1.5 m either side of the straight line: each corner a slow-down, none needed.
  const Vec3 along = m.goal - m.start, across = Vec3(-along.y(), along.x(), 0).normalized();
  Path line{m.start};
  for (int k = 1; k <= 3; ++k) line.push_back(m.start + along * (k / 4.0) + across * (k % 2 ? 1.5 : -1.5));
  line.push_back(m.goal);
  const auto before = planning::score_island_best(cost, 0, line);
  ASSERT_TRUE(before.cost.flyable);
  const auto after = planning::drop_needless_waypoints(m, cost, before);
  EXPECT_EQ(after.path.size(), 2u);
  EXPECT_LT(after.cost.J_total, before.cost.J_total);
  EXPECT_LT(after.cost.flight_time_s, before.cost.flight_time_s);  // no slowing down at each one
  m.planner.params["prune_waypoints"] = 0;
  EXPECT_EQ(planning::drop_needless_waypoints(m, cost, before).path.size(), line.size());
}

TEST(DropNeedlessWaypoints, KeepsTheWaypointsThatKeepTheMarginFromTheTrees) {
  auto m = orchard();
  const auto r = planning::plan_mission(m, {}, {});
  ASSERT_TRUE(r.cost.flyable);
  const cost::CostModel cost(m);
  const auto pruned = planning::drop_needless_waypoints(m, cost, planning::score_island_best(cost, 0, r.path));
  EXPECT_TRUE(pruned.cost.flyable);
  EXPECT_GE(pruned.cost.min_clearance_m, std::min(r.cost.min_clearance_m, planning::planning_margin_m(m)));
  EXPECT_GT(pruned.path.size(), 2u);  // the straight line runs through a tree in every row
}
