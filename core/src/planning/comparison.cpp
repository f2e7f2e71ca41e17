#include "uavplan/planning/comparison.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <thread>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/planning/planning_margin.hpp"

namespace uavplan::planning {

double baseline_budget(const mission::Mission& mission, const PlanResult& planned, std::optional<double> budget_s) {
  const double budget = budget_s.value_or(planned.wall_time_s);
  // OMPL needs a positive budget; a plan that took no measurable time still
  // gives RRT* a millisecond.
  return std::clamp(budget, 1e-3, std::max(1e-3, mission.planner.deadline_s));
}

namespace {

// One OMPL run of a comparison: which planner, and whether in the trees
// widened by the plan's margin.
struct BaselineRun {
  std::size_t baseline;
  bool widened;
};

// `algorithm` on `mission` (widened by `margin_m` when positive) with the
// plan's seed and weighting, scored in the real world.
PlanResult run_baseline(const mission::Mission& mission, const PlanResult& planned, const char* algorithm,
                        double budget_s, double margin_m, const optim::Termination& termination) {
  mission::Mission m = mission;
  m.planner.algorithm = algorithm;
  m.planner.seed = planned.seed;
  m.planner.params = {{"budget_s", budget_s}};
  PlanResult r = plan_mission(margin_m > 0 ? widened_mission(m, margin_m) : m, {planned.energy_ignored}, termination);
  if (!sampler_found(r))
    forget_unfound_path(r);
  else if (margin_m > 0)
    r.cost =
        cost::CostModel(mission, planned.energy_ignored ? 0.0 : mission.weights.energy).breakdown(r.path, r.speeds);
  return r;
}

// Runs `count` jobs on up to `workers` threads, each job on one thread
// from start to end (a run's wall-clock budget is its own core's time, as
// long as there are no more workers than cores). The first exception is
// rethrown once all have stopped.
template <class Job>
void run_on_workers(std::size_t count, unsigned workers, const Job& job) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) {
      try {
        job(i);
      } catch (...) {
        if (!failed.exchange(true)) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  const std::size_t n = std::min<std::size_t>(count, std::max(1U, workers));
  for (std::size_t t = 1; t < n; ++t) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

Comparison compare_with_baselines(const mission::Mission& mission, const PlanResult& planned, double budget_s,
                                  const optim::Termination& termination, unsigned workers) {
  Comparison c;
  c.planned = planned;
  c.budget_s = budget_s;
  // The margin the plan kept (the same choice planning made: deterministic), unless it planned again without.
  c.margin_m = planned.margin_dropped ? 0.0 : searched_mission(mission, false).margin_m;
  std::vector<BaselineRun> runs;
  for (std::size_t b = 0; b < kBaselineAlgorithms.size(); ++b) runs.push_back({b, false});
  if (c.margin_m > 0)
    for (std::size_t b = 0; b < kBaselineAlgorithms.size(); ++b) runs.push_back({b, true});
  std::vector<PlanResult> results(runs.size());
  if (workers == 0) workers = std::max(1U, std::thread::hardware_concurrency());
  run_on_workers(runs.size(), workers, [&](std::size_t i) {
    const auto& run = runs[i];
    results[i] = run_baseline(mission, planned, kBaselineAlgorithms[run.baseline], budget_s,
                              run.widened ? c.margin_m : 0.0, termination);
  });
  c.baselines.resize(kBaselineAlgorithms.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    Baseline& b = c.baselines[runs[i].baseline];
    (runs[i].widened ? b.with_margin.emplace() : b.world) = std::move(results[i]);
  }
  return c;
}

std::string baseline_display_name(const std::string& algorithm) {
  if (algorithm == kRrtStar) return "RRT*";
  if (algorithm == kInformedRrtStar) return "informed RRT*";
  if (algorithm == kBitStar) return "BIT*";
  return algorithm;
}

bool sampler_found(const PlanResult& r) { return r.time_to_first_solution_s >= 0 && r.path.size() >= 2; }

bool baseline_found(const Comparison& c) { return sampler_found(c.rrtstar()); }

void forget_unfound_path(PlanResult& result) {
  cost::CostBreakdown none;  // every check false
  none.length_m = none.J_range = none.J_safe = none.J_task = none.J_area = NAN;
  none.energy_J = none.J_energy = none.min_clearance_m = none.flight_time_s = NAN;
  none.battery_percent = none.max_airspeed_mps = NAN;
  none.J_total = INFINITY;
  none.energy_model = result.cost.energy_model;
  result.cost = none;
  result.path.clear();
  result.speeds.clear();
  result.time_to_first_solution_s = -1;
}

PlanResult plan_energy_ignored_twin(const mission::Mission& mission, const optim::Termination& termination) {
  PlanResult r = plan_mission(mission, {true}, termination);
  score_energy_aware(mission, r);
  return r;
}

void score_energy_aware(const mission::Mission& mission, PlanResult& result) {
  result.cost = cost::CostModel(mission).breakdown(result.path, result.speeds);
}

double energy_saving_percent(const Comparison& c) {
  if (!c.energy_ignored) return NAN;
  const double aware = c.planned.cost.energy_J, ignored = c.energy_ignored->cost.energy_J;
  return std::isfinite(aware) && std::isfinite(ignored) && ignored > 0 ? 100 * (ignored - aware) / ignored : NAN;
}

}  // namespace uavplan::planning
