// The plan against OMPL's RRT*, informed RRT* and BIT* at equal wall time,
// in the world and with the plan's margin (comparison.hpp, issue 29).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <thread>

#include "planning_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"

using namespace uavplan;
using planning_fixture::orchard;

namespace {

// A side of a hand-made comparison: found (a path of two points) with these figures, or not.
planning::PlanResult side(const char* algorithm, double J, double clearance, bool found = true) {
  planning::PlanResult r;
  r.algorithm = algorithm;
  if (!found) {
    planning::forget_unfound_path(r);
    return r;
  }
  r.path = {Vec3(0, 0, 5), Vec3(10, 0, 5)};
  r.time_to_first_solution_s = 0.01;
  r.cost.J_total = J;
  r.cost.min_clearance_m = clearance;
  return r;
}

}  // namespace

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

TEST(Comparison, EachOmplPlannerRunsWithThePlansSeedInTheWorldAndWithItsMargin) {
  auto m = orchard();
  m.planner = planning::with_preset(m.planner, planning::kDefaultPreset, false);  // it keeps a margin
  m.planner.islands = 1;
  m.planner.seed = 3;
  const auto planned = planning::plan_mission(m, {true}, {});
  // A generous budget (RRT*'s first orchard solution takes about 1 ms): the
  // comparison takes no iteration cap, only a wall-clock budget.
  const auto c = planning::compare_with_baselines(m, planned, 0.3);
  ASSERT_EQ(c.baselines.size(), 3u);
  ASSERT_GT(c.margin_m, 0);  // the orchard's default keeps a planning margin
  const cost::CostModel real(m, 0.0);
  for (std::size_t b = 0; b < 3; ++b) {
    const auto& base = c.baselines[b];
    SCOPED_TRACE(planning::kBaselineAlgorithms[b]);
    EXPECT_EQ(base.world.algorithm, planning::kBaselineAlgorithms[b]);
    ASSERT_TRUE(base.with_margin.has_value());
    for (const auto* r : {&base.world, &*base.with_margin}) {
      EXPECT_EQ(r->seed, 3u);
      EXPECT_TRUE(r->energy_ignored);
      ASSERT_TRUE(planning::sampler_found(*r));
      EXPECT_GE(r->wall_time_s, 0.3 * 0.9);  // each run its whole budget
      // Scored in the real world, the one with the margin too.
      const auto again = real.breakdown(r->path, r->speeds);
      EXPECT_DOUBLE_EQ(r->cost.J_total, again.J_total);
      EXPECT_DOUBLE_EQ(r->cost.min_clearance_m, again.min_clearance_m);
      EXPECT_EQ(r->cost.flyable, again.flyable);
    }
    // (In the world an OMPL path may hug a trunk the autopilot's corner then
    // cuts: flyable or not as scored, which is what the table says.)
    // In the widened trees it keeps more room than in the real ones.
    EXPECT_GT(base.with_margin->cost.min_clearance_m, base.world.cost.min_clearance_m);
  }
  EXPECT_EQ(&c.rrtstar(), &c.baselines[0].world);
  const auto j = planning::comparison_to_json(m, c);
  EXPECT_EQ(j["budget_s"].get<double>(), 0.3);
  EXPECT_EQ(j["planned"]["J_total"].get<double>(), planned.cost.J_total);
  EXPECT_EQ(j["baseline"]["algorithm"].get<std::string>(), "rrtstar");
  const bool planned_lower = planned.cost.J_total < c.rrtstar().cost.J_total;
  EXPECT_EQ(j["lower_cost"].get<std::string>(), planned_lower ? "gepso" : "rrtstar");
  EXPECT_DOUBLE_EQ(j["J_total_ratio_baseline_to_planned"].get<double>(),
                   c.rrtstar().cost.J_total / planned.cost.J_total);
  EXPECT_EQ(j["baseline_with_margin"]["J_total"].get<double>(), c.baselines[0].with_margin->cost.J_total);
  ASSERT_EQ(j["baselines"].size(), 3u);
  for (std::size_t b = 0; b < 3; ++b) {
    const auto& jb = j["baselines"][b];
    EXPECT_EQ(jb["algorithm"].get<std::string>(), planning::kBaselineAlgorithms[b]);
    EXPECT_EQ(jb["world"]["J_total"].get<double>(), c.baselines[b].world.cost.J_total);
    EXPECT_EQ(jb["with_margin"]["min_clearance_m"].get<double>(), c.baselines[b].with_margin->cost.min_clearance_m);
    EXPECT_TRUE(jb["with_margin"]["found"].get<bool>());
  }
}

TEST(Comparison, OneWorkerOrTwoGiveEveryRunItsBudget) {
  auto m = orchard();
  planning::PlanResult planned;
  planned.algorithm = "gepso";
  planned.seed = 2;
  planned.margin_dropped = true;  // no margin: three runs
  planned.path = {m.start, m.goal};
  planned.cost = cost::CostModel(m).breakdown(planned.path);
  for (unsigned workers : {1U, 2U}) {
    const auto c = planning::compare_with_baselines(m, planned, 0.05, {}, workers);
    ASSERT_EQ(c.baselines.size(), 3u);
    EXPECT_EQ(c.margin_m, 0);
    for (const auto& b : c.baselines) {
      EXPECT_FALSE(b.with_margin.has_value());
      EXPECT_TRUE(planning::sampler_found(b.world)) << b.world.algorithm;
      EXPECT_GE(b.world.wall_time_s, 0.05 * 0.9) << b.world.algorithm;
    }
  }
}

TEST(Comparison, RrtStarRepeatsPerSeedWhileTheOtherOmplRunsShareTheCores) {
  // Its RNGs are seeded per call (rrtstar.cpp): informed RRT* and BIT* on
  // other threads, drawing from OMPL's process-wide generator, change
  // nothing in it. At a fixed iteration count, as `plan --algorithm
  // rrtstar --param max_iterations=N` repeats.
  auto m = orchard();
  const auto run = [&](const char* algorithm, std::map<std::string, double> params) {
    auto mm = m;
    mm.planner.algorithm = algorithm;
    mm.planner.seed = 7;
    mm.planner.params = std::move(params);
    return planning::plan_mission(mm, {}, {});
  };
  const std::map<std::string, double> fixed{{"budget_s", 60}, {"max_iterations", 3000}};
  const auto alone = run(planning::kRrtStar, fixed);
  planning::PlanResult informed, bit;
  std::thread a([&] { informed = run(planning::kInformedRrtStar, {{"budget_s", 0.2}}); });
  std::thread b([&] { bit = run(planning::kBitStar, {{"budget_s", 0.2}}); });
  const auto beside = run(planning::kRrtStar, fixed);
  a.join();
  b.join();
  ASSERT_TRUE(planning::sampler_found(alone));
  EXPECT_EQ(beside.path, alone.path);
  EXPECT_EQ(beside.cost.J_total, alone.cost.J_total);
  EXPECT_TRUE(planning::sampler_found(informed) && planning::sampler_found(bit));
}

TEST(Comparison, AnOmplPlannerThatFindsNoPathHasNoneAndNoFigures) {
  // The maze's nine walls take RRT* 1.3-2.7 s to its first solution: in
  // 10 ms it finds none. It reported the straight line through the walls,
  // scored, which the plot drew as RRT*'s path.
  const auto m = mission::load_mission_file(std::string(UAVPLAN_TEST_DATA) + "/maze-9-walls.yaml");
  planning::PlanResult planned;
  planned.algorithm = "gepso";
  planned.seed = 1;
  planned.path = {m.start, m.goal};
  planned.cost = cost::CostModel(m).breakdown(planned.path);
  const auto c = planning::compare_with_baselines(m, planned, 0.01);
  EXPECT_FALSE(planning::baseline_found(c));
  ASSERT_EQ(c.baselines.size(), 3u);
  std::size_t none = 0;
  for (const auto& b : c.baselines) {
    if (planning::sampler_found(b.world)) continue;
    ++none;
    EXPECT_TRUE(b.world.path.empty() && b.world.speeds.empty());
    EXPECT_FALSE(b.world.cost.feasible || b.world.cost.collision_free || b.world.cost.flyable);
    EXPECT_TRUE(std::isinf(b.world.cost.J_total));
  }
  const auto j = planning::comparison_to_json(m, c);
  EXPECT_FALSE(j["baseline"]["found"].get<bool>());
  EXPECT_TRUE(j["planned"]["found"].get<bool>());
  EXPECT_TRUE(j["baseline"]["waypoints_enu"].empty());
  EXPECT_TRUE(j["baseline"]["J_total"].is_null() && j["baseline"]["length_m"].is_null());
  EXPECT_TRUE(j["baseline"]["time_to_first_solution_s"].is_null());
  // Any plan costs less than none.
  EXPECT_EQ(j["lower_cost"].get<std::string>(), "gepso");
  EXPECT_TRUE(j["J_total_ratio_baseline_to_planned"].is_null());
  const auto note = planning::unfound_note(c);
  ASSERT_TRUE(note.has_value());
  EXPECT_EQ(note->rfind("RRT*", 0), 0u) << *note;
  EXPECT_NE(note->find(none == 1 ? " found no path in its 0.010 s budget (seed 1)"
                                 : " found no path in their 0.010 s budget (seed 1)"),
            std::string::npos)
      << *note;
}

TEST(Comparison, TheClearanceNoteNamesEachBaselineWhoseLowerCostPassesCloser) {
  const auto m = orchard();
  planning::Comparison c;
  c.planned = side("gepso", 100, 1.0);
  c.planned.seed = 4;
  c.budget_s = 0.5;
  c.margin_m = 1;
  c.baselines = {{side("rrtstar", 95, 0.1), side("rrtstar", 99, 1.1)},
                 {side("informed-rrtstar", 101, 0.0), side("informed-rrtstar", 102, 1.0)},
                 {side("bitstar", 96, 0.2), side("bitstar", 0, 0, false)}};
  EXPECT_EQ(planning::clearance_note(m, c).value_or(""),
            "rrtstar's and bitstar's lower J_total come with less room: they pass 0.1 m and 0.2 m beyond r + r_safe, "
            "the plan 1 m (the plan keeps a 1 m planning margin, they none); with the same margin rrtstar reaches "
            "J_total 99 and bitstar finds no path");
  EXPECT_EQ(planning::unfound_note(c).value_or(""),
            "BIT* with the margin found no path in its 0.500 s budget (seed 4)");
  // One baseline: the sentence of old (issue 31).
  c.baselines[2].world = side("bitstar", 100.5, 0.2);
  EXPECT_EQ(planning::clearance_note(m, c).value_or(""),
            "rrtstar's lower J_total comes with less room: it passes 0.1 m beyond r + r_safe, the plan 1 m (the "
            "plan keeps a 1 m planning margin, rrtstar none); with the same margin rrtstar reaches J_total 99");
  // None lower and closer: no note.
  c.baselines[0].world = side("rrtstar", 100.5, 0.1);
  EXPECT_FALSE(planning::clearance_note(m, c).has_value());
  EXPECT_EQ(planning::comparison_to_json(m, c)["clearance_note"], nullptr);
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
