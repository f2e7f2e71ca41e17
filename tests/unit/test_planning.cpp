// Planning the paper's orchard mission in process, and the files it writes.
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
#include "uavplan/planning/landing_check.hpp"
#include "uavplan/planning/path_problem.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/planning/swarm_plan.hpp"
#include "uavplan/planning/waypoint_acceptance.hpp"

using namespace uavplan;
using planning_fixture::flown_length;
using planning_fixture::orchard;

TEST(Planning, Gepso100x100FindsAFeasibleCollisionFreeOrchardPath) {
  auto m = orchard();  // the paper's GEPSO, 100 x 100, on the mission's 4 islands
  for (std::uint64_t seed : {1, 2, 3}) {
    m.planner.seed = seed;
    const auto r = planning::plan_mission(m, {}, {});
    EXPECT_TRUE(r.cost.feasible) << "seed " << seed << " J " << r.cost.J_total;
    EXPECT_TRUE(r.cost.collision_free) << "seed " << seed;
    EXPECT_GT(r.cost.min_clearance_m, 0) << "seed " << seed;
    EXPECT_EQ(r.evaluations, 4 * (100u + 100 * 100));
    // The 10 waypoints: ArduCopter flies every one (acceptance_radius_m 0).
    EXPECT_EQ(r.path.size(), 12u);
    EXPECT_EQ(r.merged_waypoints, 0);
    EXPECT_EQ(r.path.front(), m.start);
    EXPECT_EQ(r.path.back(), m.goal);
    // What is reported is what the cost model says of the path.
    EXPECT_DOUBLE_EQ(r.cost.J_total, cost::CostModel(m).total(r.path));
    EXPECT_NEAR(r.cost.length_m, flown_length(m, r.path), 1e-9);
  }
}

TEST(Planning, TunedGepsoOnOneIslandIsFeasibleAndNearTheStraightLine) {
  auto m = orchard();
  m.planner.islands = 1;
  m.planner.params = {{"init_line", 0.1}, {"vrand_decay", 1}};
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    m.planner.seed = seed;
    const auto r = planning::plan_mission(m, {}, {});
    EXPECT_TRUE(r.cost.feasible) << "seed " << seed;
    // The straight line is 72.63 m; the shortest way round the trees 72.93 m.
    EXPECT_LT(r.cost.length_m, 72.93 * 1.1) << "seed " << seed;
  }
}

TEST(Planning, RefinementOnlyImprovesAndCountsItsEvaluations) {
  auto m = orchard();
  m.planner.islands = 1;
  m.planner.params = {{"init_line", 0.1}};
  const auto plain = planning::plan_mission(m, {}, {});
  m.planner.params["refine_evals"] = 500;
  const auto refined = planning::plan_mission(m, {}, {});
  EXPECT_LE(refined.cost.J_total, plain.cost.J_total);
  EXPECT_EQ(refined.evaluations, plain.evaluations + 500);
}

TEST(Planning, EnergyIgnoredPlansWithoutTheEnergyTerm) {
  auto m = orchard();
  m.planner.islands = 1;
  const auto r = planning::plan_mission(m, {true}, {});
  EXPECT_TRUE(r.energy_ignored);
  EXPECT_DOUBLE_EQ(r.cost.J_total, r.cost.J_range + r.cost.J_safe + r.cost.J_task);
  EXPECT_GT(r.cost.energy_J, 0);
}

TEST(Planning, SameSeedAndIslandsGiveTheSameResult) {
  auto m = orchard();
  m.planner.iterations = 30;
  m.planner.migration.timeout_ms = 30000;  // no timeouts: reproducible
  const auto a = planning::plan_mission(m, {}, {});
  const auto b = planning::plan_mission(m, {}, {});
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.convergence, b.convergence);
}

TEST(ResultJson, HasTheSpecFieldsAndGeodeticWaypoints) {
  auto m = orchard();
  m.planner.islands = 1;
  m.planner.iterations = 5;
  const auto r = planning::plan_mission(m, {}, {});
  const auto j = io::plan_result_to_json(m, r);
  for (const char* key :
       {"length_m", "J_range", "J_safe", "J_task", "energy_J", "J_energy", "J_total", "feasible", "collision_free",
        "waypoints_enu", "waypoints_geodetic", "convergence", "evaluations", "wall_time_s", "algorithm", "seed"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["waypoints_enu"].size(), r.path.size());
  EXPECT_EQ(j["waypoints_geodetic"].size(), r.path.size());
  EXPECT_NEAR(j["waypoints_geodetic"][0][0].get<double>(), 12.233194, 1e-7);
  EXPECT_NEAR(j["waypoints_geodetic"][0][1].get<double>(), 109.114557, 1e-7);
  EXPECT_NEAR(j["waypoints_geodetic"][0][2].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(j["convergence"].size(), 5u);
}

TEST(MissionPlannerFile, HomeTakeoffWaypointsLand) {
  const auto m = orchard();
  const Path p{m.start, {30, 20, 3}, m.goal};
  const std::string wpl = io::to_qgc_wpl(m, p);
  std::istringstream in(wpl);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "QGC WPL 110");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::istringstream fields(line);
    for (std::string c; std::getline(fields, c, '\t');) cols.push_back(c);
    ASSERT_EQ(cols.size(), 12u) << line;
    rows.push_back(cols);
  }
  ASSERT_EQ(rows.size(), 6u);  // home, takeoff, speed, 2 waypoints, land
  EXPECT_EQ(rows[0][1], "1");  // home is current
  EXPECT_EQ(rows[0][3], "16");
  EXPECT_EQ(rows[1][3], "22");  // takeoff
  EXPECT_EQ(rows[1][2], "3");   // relative altitude frame
  EXPECT_NEAR(std::stod(rows[1][10]), 2.0, 1e-3);
  // DO_CHANGE_SPEED: the horizontal part of the speed the energy assumes on
  // the first leg (ArduCopter's WPNAV_SPEED is horizontal), rounded down to 1 cm/s.
  EXPECT_EQ(rows[2][3], "178");
  const Vec3 leg = p[1] - p[0];
  const double horizontal = m.vehicle.cruise_speed_mps * leg.head<2>().norm() / leg.norm();
  EXPECT_LE(std::stod(rows[2][5]), horizontal);
  EXPECT_GT(std::stod(rows[2][5]), horizontal - 0.0101);
  EXPECT_EQ(rows[3][3], "16");
  EXPECT_NEAR(std::stod(rows[3][10]), 3.0, 1e-3);
  EXPECT_EQ(rows[5][3], "21");  // land
  EXPECT_NEAR(std::stod(rows[4][8]), 12.233411, 1e-7);
}

TEST(MissionPlannerFile, NeedsAGeodeticMission) {
  auto m = orchard();
  m.geo.reset();
  EXPECT_THROW(io::to_qgc_wpl(m, {m.start, m.goal}), std::invalid_argument);
}

TEST(RrtStar, FindsACollisionFreeOrchardPathScoredByTheCostModel) {
  auto m = orchard();
  m.planner.algorithm = "rrtstar";
  // An iteration cap ends the run, not the clock: the same iterations on any
  // machine (the budget only bounds a run that hangs).
  m.planner.params = {{"budget_s", 60.0}, {"max_iterations", 5000}};
  const auto r = planning::plan_mission(m, {}, {});
  EXPECT_EQ(r.algorithm, "rrtstar");
  EXPECT_TRUE(r.cost.collision_free);
  EXPECT_TRUE(r.cost.feasible) << "J " << r.cost.J_total;
  EXPECT_GT(r.cost.min_clearance_m, 0);
  EXPECT_EQ(r.path.front(), m.start);
  EXPECT_EQ(r.path.back(), m.goal);
  EXPECT_GE(r.time_to_first_solution_s, 0);
  EXPECT_LE(r.time_to_first_solution_s, r.wall_time_s);
  EXPECT_DOUBLE_EQ(r.cost.J_total, cost::CostModel(m).total(r.path));
  EXPECT_NEAR(r.cost.length_m, flown_length(m, r.path), 1e-9);
  // The orchard's shortest way round is 72.93 m; RRT* is a sampling planner.
  EXPECT_LT(r.cost.length_m, 72.93 * 1.05) << r.cost.length_m;  // 73.80 m (1.012x) with this seed
}

TEST(RrtStar, UnknownOptionIsRejected) {
  auto m = orchard();
  m.planner.algorithm = "rrtstar";
  m.planner.params = {{"budget", 1.0}};
  EXPECT_THROW(planning::plan_mission(m, {}, {}), std::invalid_argument);
}

TEST(RrtStar, OneSeedRepeatsInOneProcessAndAnotherDoesNot) {
  auto m = orchard();
  m.planner.algorithm = "rrtstar";
  // An iteration cap, not the clock, ends these runs: then a seed repeats exactly.
  m.planner.params = {{"budget_s", 60.0}, {"max_iterations", 1500}};
  const auto run = [&](std::uint64_t seed) {
    m.planner.seed = seed;
    return planning::plan_mission(m, {}, {});
  };
  const auto a = run(7), b = run(8), again = run(7);
  ASSERT_TRUE(a.cost.collision_free);
  EXPECT_EQ(a.path, again.path);
  EXPECT_EQ(a.cost.J_total, again.cost.J_total);
  EXPECT_NE(a.path, b.path);
}

TEST(Planning, ALongCorridorGetsTheWaypointsItsRouteNeedsAndTimeToSearch) {
  auto m = test::corridor_mission(800, 1280, 35, 30);
  m.planner = planning::with_preset(m.planner, planning::kDefaultPreset, false);
  m.planner.islands = 2;
  m.planner.deadline_s = 3;
  m.planner.waypoints = 0;  // auto
  const auto t0 = std::chrono::steady_clock::now();
  const auto searched = planning::searched_mission(m, true);
  const double routes_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(searched.routes.empty());
  // (Their time against kRouteShare of the deadline is the benchmark's, plan_corridor: no timed assertion.)
  std::printf("corridor routes in %.2f s of a %.1f s deadline\n", routes_s, m.planner.deadline_s);
  const int waypoints = planning::resolved_waypoints(m, &searched.routes);
  EXPECT_EQ(waypoints, static_cast<int>(searched.routes.front().polyline.size()));  // the corners and two more
  EXPECT_GT(waypoints, 64);
#ifndef UAVPLAN_SANITIZED_BUILD  // there every step is several times slower: 3 s is one swarm
  const auto r = planning::plan_mission(
      m, {true},
      optim::Termination(optim::Termination::Clock::now() +
                         std::chrono::milliseconds(static_cast<long>(1000 * m.planner.deadline_s))));
  EXPECT_TRUE(r.cost.flyable) << "min clearance " << r.cost.min_clearance_m;
  // More than the first swarm's evaluations: the search had time to run.
  EXPECT_GT(r.evaluations, static_cast<std::size_t>(4 * m.planner.islands * m.planner.particles));
#endif
}

// The waypoint bound follows the mission: what the swarms may allocate for
// its islands x particles, and kMaxWaypoints, checked before allocation.
TEST(Planning, AutoWaypointsStayWithinWhatTheSwarmsMayAllocate) {
  using mission::limits::max_waypoints;
  EXPECT_EQ(max_waypoints(1, 100), mission::limits::kMaxWaypoints);
  const int most = max_waypoints(256, 10'000);
  EXPECT_GE(most, 3);
  EXPECT_LE(mission::limits::swarm_bytes(256, 10'000, most), mission::limits::kMaxSwarmBytes);
  EXPECT_GT(mission::limits::swarm_bytes(256, 10'000, most + 1), mission::limits::kMaxSwarmBytes);
  planning::ReferenceRoute route;
  for (int k = 0; k < 700; ++k) route.polyline.push_back({1.0 * k, k % 2 == 0 ? 0.0 : 1.0, 2});
  EXPECT_EQ(planning::waypoints_for({route}, 10'000), mission::limits::kMaxWaypoints);
  EXPECT_EQ(planning::waypoints_for({route}, most), most);
}
