#include "landed_comparison.hpp"

#include "convert.hpp"
#include "uavplan/planning/landing_check.hpp"
#include "validation.hpp"

namespace uavplan::dds {

namespace {

// The side's name in what the client says: "the baseline" (RRT*, as of old),
// "the bitstar baseline with the margin".
std::string side_name(std::size_t baseline, bool widened) {
  const std::string name =
      baseline == 0 ? "the baseline" : "the " + std::string(planning::kBaselineAlgorithms[baseline]) + " baseline";
  return widened ? name + " with the margin" : name;
}

}  // namespace

LandedComparison land_comparison(const msg::ComparisonReport& report, const mission::Mission& m,
                                 const planning::PlanResult& planned) {
  LandedComparison landed;
  if (const auto bad = check_comparison_report(report)) {
    landed.side = "the report";
    landed.disagreement = bad->message;
    return landed;
  }
  planning::Comparison c;
  c.planned = planned;
  c.budget_s = report.budget_s();
  c.margin_m = report.margin_m();
  c.baselines.clear();
  for (std::size_t b = 0; b < planning::kBaselineAlgorithms.size(); ++b) {
    // A comparator that does not run informed RRT* or BIT* leaves their fields empty.
    if (b > 0 && str(baseline_figures(report, b, false).algorithm()).empty()) continue;
    planning::Baseline& baseline = c.baselines.emplace_back();
    for (const bool widened : {false, true}) {
      if (widened && !(c.margin_m > 0)) continue;
      planning::PlanResult r = plan_result_from_figures(baseline_figures(report, b, widened));
      r.algorithm = planning::kBaselineAlgorithms[b];
      r.seed = report.seed();
      r.energy_ignored = planned.energy_ignored;
      // None found: nothing to re-check. (A comparator that sends the
      // straight line it scored, with no first solution, says the same.)
      if (!planning::sampler_found(r)) {
        planning::forget_unfound_path(r);
      } else if (const auto check = planning::recheck_landed(m, r); !check.disagreement.empty()) {
        landed.side = side_name(b, widened);
        landed.disagreement = check.disagreement;
        return landed;
      }
      (widened ? baseline.with_margin.emplace() : baseline.world) = std::move(r);
    }
  }
  landed.comparison = std::move(c);
  return landed;
}

}  // namespace uavplan::dds
