// Planning the paper's orchard mission in process, and the files it writes.
#include <gtest/gtest.h>

#include <cstdio>

#include <chrono>
#include <cmath>

#include "mission_fixture.hpp"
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
#include "uavplan/planning/swarm_plan.hpp"
#include "uavplan/planning/waypoint_acceptance.hpp"

using namespace uavplan;

namespace {
// The path's length summed here, segment by segment: not the cost model's.
double hand_length(const Path& path) {
  double length = 0;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) length += (path[j + 1] - path[j]).norm();
  return length;
}
// The length of the track ArduCopter flies of the path (the default autopilot):
// its corners cut, so within the polyline's length and a few metres of it.
double flown_length(const mission::Mission& m, const Path& path, const std::vector<double>& speeds = {}) {
  const auto flown = cost::CostModel(m).flown(path, speeds);
  EXPECT_TRUE(flown.has_value());
  EXPECT_LE(flown->length_m, hand_length(path) + 0.5);
  return flown->length_m;
}
mission::Mission orchard() { return mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml"); }
}  // namespace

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

TEST(Comparison, BudgetIsThePlansWallTimeUnlessGivenAndNeverPastTheDeadline) {
  const auto m = orchard();
  planning::PlanResult planned;
  planned.wall_time_s = 0.25;
  EXPECT_DOUBLE_EQ(planning::baseline_budget(m, planned, std::nullopt), 0.25);
  EXPECT_DOUBLE_EQ(planning::baseline_budget(m, planned, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(planning::baseline_budget(m, planned, 1e9), m.planner.deadline_s);
  planned.wall_time_s = 0;
  EXPECT_DOUBLE_EQ(planning::baseline_budget(m, planned, std::nullopt), 1e-3);
}

TEST(Comparison, RrtStarRunsWithThePlansSeedAndWeightingAndTheJsonSaysWhoWon) {
  auto m = orchard();
  m.planner.islands = 1;
  m.planner.params = {{"init_line", 0.1}};
  m.planner.seed = 3;
  const auto planned = planning::plan_mission(m, {true}, {});
  // A generous budget (RRT*'s first orchard solution takes about 1 ms): the
  // comparison takes no iteration cap, only a wall-clock budget.
  const auto c = planning::compare_with_rrtstar(m, planned, 1.0);
  EXPECT_EQ(c.baseline.algorithm, "rrtstar");
  EXPECT_EQ(c.baseline.seed, 3u);
  EXPECT_TRUE(c.baseline.energy_ignored);
  EXPECT_TRUE(c.baseline.cost.collision_free);
  EXPECT_DOUBLE_EQ(c.baseline.cost.J_total, cost::CostModel(m, 0.0).total(c.baseline.path));
  const auto j = planning::comparison_to_json(m, c);
  EXPECT_EQ(j["budget_s"].get<double>(), 1.0);
  EXPECT_EQ(j["planned"]["J_total"].get<double>(), planned.cost.J_total);
  const bool planned_lower = planned.cost.J_total < c.baseline.cost.J_total;
  EXPECT_EQ(j["lower_cost"].get<std::string>(), planned_lower ? "gepso" : "rrtstar");
  EXPECT_DOUBLE_EQ(j["J_total_ratio_baseline_to_planned"].get<double>(),
                   c.baseline.cost.J_total / planned.cost.J_total);
}

TEST(Comparison, RrtStarThatFindsNoPathHasNoneAndNoFigures) {
  // The maze's nine walls take RRT* 1.3-2.7 s to its first solution: in
  // 10 ms it finds none. It reported the straight line through the walls,
  // scored, which the plot drew as RRT*'s path.
  const auto m = mission::load_mission_file(std::string(UAVPLAN_TEST_DATA) + "/maze-9-walls.yaml");
  planning::PlanResult planned;
  planned.algorithm = "gepso";
  planned.path = {m.start, m.goal};
  planned.cost = cost::CostModel(m).breakdown(planned.path);
  const auto c = planning::compare_with_rrtstar(m, planned, 0.01);
  EXPECT_FALSE(planning::baseline_found(c));
  EXPECT_TRUE(c.baseline.path.empty());
  EXPECT_TRUE(c.baseline.speeds.empty());
  EXPECT_FALSE(c.baseline.cost.feasible || c.baseline.cost.collision_free || c.baseline.cost.flyable);
  const auto j = planning::comparison_to_json(m, c);
  EXPECT_FALSE(j["baseline"]["found"].get<bool>());
  EXPECT_TRUE(j["planned"]["found"].get<bool>());
  EXPECT_TRUE(j["baseline"]["waypoints_enu"].empty());
  EXPECT_TRUE(j["baseline"]["J_total"].is_null() && j["baseline"]["length_m"].is_null());
  EXPECT_TRUE(j["baseline"]["time_to_first_solution_s"].is_null());
  // Any plan costs less than none.
  EXPECT_EQ(j["lower_cost"].get<std::string>(), "gepso");
  EXPECT_TRUE(j["J_total_ratio_baseline_to_planned"].is_null());
}

TEST(Comparison, TheEnergyIgnoredTwinIsScoredInFullAndGivesTheSaving) {
  auto m = orchard();
  m.planner.islands = 1;
  m.planner.params = {{"init_line", 0.1}, {"vrand_decay", 1}};
  planning::Comparison c;
  c.planned = planning::plan_mission(m, {}, {});
  EXPECT_TRUE(std::isnan(planning::energy_saving_percent(c)));  // nothing to compare with yet
  c.energy_ignored = planning::plan_energy_ignored_twin(m);
  EXPECT_TRUE(c.energy_ignored->energy_ignored);
  EXPECT_DOUBLE_EQ(c.energy_ignored->cost.J_total, cost::CostModel(m).total(c.energy_ignored->path));
  const double e_aware = c.planned.cost.energy_J, e_ignored = c.energy_ignored->cost.energy_J;
  EXPECT_DOUBLE_EQ(planning::energy_saving_percent(c), 100 * (e_ignored - e_aware) / e_ignored);
  EXPECT_EQ(planning::comparison_to_json(m, c)["energy_ignored"]["energy_J"].get<double>(), e_ignored);
}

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
