// A comparator's report where it lands at the client (landed_comparison.hpp,
// rule 4): every OMPL side in it survives the trip, and a forged path in any
// of them rejects the report, naming the side.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "convert.hpp"
#include "landed_comparison.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/presets.hpp"
#include "validation.hpp"

using namespace uavplan;

namespace {

struct Compared {
  mission::Mission mission = mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml");
  planning::PlanResult planned;
  planning::Comparison comparison;
  msg::ComparisonReport report;

  Compared() {
    mission.planner = planning::with_preset(mission.planner, planning::kDefaultPreset, false);  // it keeps a margin
    mission.planner.islands = 1;
    mission.planner.iterations = 40;
    mission.planner.seed = 6;
    planned = planning::plan_mission(mission, {}, {});
    comparison = planning::compare_with_baselines(mission, planned, 0.05);
    report.code(msg::NONE);
    report.seed(planned.seed);
    report.budget_s(comparison.budget_s);
    report.margin_m(comparison.margin_m);
    report.pool(dds::figures_to_msg(planned));
    dds::baselines_to_report(comparison, report);
  }
};

// What a forger sends: the straight line through the orchard's trees, marked flyable.
msg::PlannerFigures forged(const mission::Mission& m, const char* algorithm) {
  planning::PlanResult r;
  r.algorithm = algorithm;
  r.path = {m.start, m.goal};
  r.cost = cost::CostModel(m).breakdown(r.path);
  r.cost.flyable = r.cost.feasible = r.cost.collision_free = true;
  r.cost.min_clearance_m = 5;
  r.time_to_first_solution_s = 0.001;
  return dds::figures_to_msg(r);
}

}  // namespace

TEST(ComparisonReport, EveryOmplSideLandsAsItWasPlanned) {
  const Compared c;
  ASSERT_GT(c.comparison.margin_m, 0);
  const auto landed = dds::land_comparison(c.report, c.mission, c.planned);
  ASSERT_TRUE(landed.comparison.has_value()) << landed.side << ": " << landed.disagreement;
  const auto& back = *landed.comparison;
  ASSERT_EQ(back.baselines.size(), 3u);
  EXPECT_EQ(back.margin_m, c.comparison.margin_m);
  for (std::size_t b = 0; b < 3; ++b) {
    const auto& sent = c.comparison.baselines[b];
    const auto& got = back.baselines[b];
    EXPECT_EQ(got.world.algorithm, planning::kBaselineAlgorithms[b]);
    EXPECT_EQ(got.world.path, sent.world.path);
    // Re-scored where it landed: the same figures as the comparator's.
    EXPECT_EQ(got.world.cost.J_total, sent.world.cost.J_total) << got.world.algorithm;
    ASSERT_TRUE(got.with_margin.has_value());
    EXPECT_EQ(got.with_margin->path, sent.with_margin->path);
    EXPECT_EQ(got.with_margin->cost.min_clearance_m, sent.with_margin->cost.min_clearance_m);
    EXPECT_EQ(got.with_margin->cost.flyable, sent.with_margin->cost.flyable);
  }
}

TEST(ComparisonReport, AForgedPathOnAnySideRejectsTheReport) {
  const Compared c;
  const struct {
    std::size_t baseline;
    bool widened;
    const char* side;
  } cases[] = {{0, true, "the baseline with the margin"},
               {1, false, "the informed-rrtstar baseline"},
               {2, true, "the bitstar baseline with the margin"}};
  for (const auto& k : cases) {
    msg::ComparisonReport report = c.report;
    dds::baseline_figures(report, k.baseline, k.widened) = forged(c.mission, planning::kBaselineAlgorithms[k.baseline]);
    const auto landed = dds::land_comparison(report, c.mission, c.planned);
    EXPECT_FALSE(landed.comparison.has_value()) << k.side;
    EXPECT_EQ(landed.side, k.side);
    EXPECT_NE(landed.disagreement.find("sent as flyable, and is not"), std::string::npos) << landed.disagreement;
  }
  // The same forged side in a report that says no margin was kept: not read, so not taken either.
  msg::ComparisonReport report = c.report;
  report.margin_m(0);
  dds::baseline_figures(report, 0, true) = forged(c.mission, planning::kRrtStar);
  const auto landed = dds::land_comparison(report, c.mission, c.planned);
  ASSERT_TRUE(landed.comparison.has_value());
  EXPECT_FALSE(landed.comparison->baselines[0].with_margin.has_value());
}

TEST(ComparisonReport, AnOlderComparatorsReportCarriesRrtStarAlone) {
  const Compared c;
  msg::ComparisonReport report = c.report;
  for (std::size_t b : {1, 2})
    for (bool widened : {false, true}) dds::baseline_figures(report, b, widened) = msg::PlannerFigures();
  const auto landed = dds::land_comparison(report, c.mission, c.planned);
  ASSERT_TRUE(landed.comparison.has_value()) << landed.disagreement;
  ASSERT_EQ(landed.comparison->baselines.size(), 1u);
  EXPECT_EQ(landed.comparison->rrtstar().path, c.comparison.rrtstar().path);
}

TEST(ComparisonReport, ABadReportIsRejectedBeforeItsPaths) {
  const Compared c;
  msg::ComparisonReport wrong_planner = c.report;
  dds::baseline_figures(wrong_planner, 2, false).algorithm("gepso");
  EXPECT_TRUE(dds::check_comparison_report(wrong_planner).has_value());
  msg::ComparisonReport no_rrtstar = c.report;
  no_rrtstar.baseline(msg::PlannerFigures());
  EXPECT_TRUE(dds::check_comparison_report(no_rrtstar).has_value());
  msg::ComparisonReport speeds = c.report;
  auto& informed = dds::baseline_figures(speeds, 1, true);
  informed.speeds(std::vector<double>(informed.waypoints().size() + 3, 5.0));
  EXPECT_TRUE(dds::check_comparison_report(speeds).has_value());
  msg::ComparisonReport margin = c.report;
  margin.margin_m(std::nan(""));
  const auto landed = dds::land_comparison(margin, c.mission, c.planned);
  EXPECT_FALSE(landed.comparison.has_value());
  EXPECT_EQ(landed.side, "the report");
  EXPECT_FALSE(dds::check_comparison_report(c.report).has_value());
}
