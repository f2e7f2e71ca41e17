#include "uavplan/planning/global_planner.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/rrtstar.hpp"
#include "uavplan/planning/selection.hpp"
#include "uavplan/planning/swarm_plan.hpp"

namespace uavplan::planning {

namespace {

// The islands of a registered swarm algorithm, on threads of this process.
class SwarmPlanner final : public GlobalPlanner {
 public:
  PlanResult plan(const mission::Mission& mission, const PlanOptions& options, const optim::Termination& termination,
                  const optim::ProgressFn& progress) const override {
    const SwarmPlan first_plan = prepare_swarm(mission, options.energy_ignored);
    PlanResult first = run(first_plan, termination, progress);
    if (termination.check() != optim::StopReason::completed || !needs_hard_round(first_plan, first.cost)) return first;
    // Again at the hard radius, in what is left of the deadline.
    PlanResult hard = run(hard_round(first_plan), termination, progress);
    hard.margin_dropped = true;
    const bool keep =
        keep_first_round({0, first.path, first.cost, first.speeds}, {1, hard.path, hard.cost, hard.speeds});
    PlanResult& kept = keep ? first : hard;
    const PlanResult& other = keep ? hard : first;
    kept.wall_time_s += other.wall_time_s;
    kept.evaluations += other.evaluations;
    return kept;
  }

 private:
  static PlanResult run(const SwarmPlan& plan, const optim::Termination& termination,
                        const optim::ProgressFn& progress) {
    const auto& ps = plan.mission.planner;
    const SwarmSearch search(plan);
    const auto began = std::chrono::steady_clock::now();
    const auto run = island::run_archipelago(ps.islands, search.algorithm(), search.problem(), search.settings(),
                                             search.policy(), termination, progress);
    PlanResult r;
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    r.algorithm = ps.algorithm;
    r.seed = ps.seed;
    r.islands = ps.islands;
    r.energy_ignored = plan.energy_ignored;
    std::vector<IslandBest> bests;
    for (const auto& island : run.islands) bests.emplace_back(island.index, island.run.best.x);
    const ScoredPath best = finish_swarm(plan, bests);
    r.best_island = best.island;
    r.path = best.path;
    r.speeds = best.speeds;
    r.cost = best.cost;
    r.merged_waypoints = best.merged_waypoints;
    r.convergence = run.convergence;
    r.evaluations = run.evaluations;
    double wait_ms = 0;
    int epochs = 0;
    for (const auto& island : run.islands) {
      wait_ms += std::chrono::duration<double, std::milli>(island.stats.wait_time).count();
      epochs += island.stats.epochs;
    }
    r.migration_wait_ms_per_epoch = epochs > 0 ? wait_ms / epochs : 0.0;
    r.stop = run.stop;
    return r;
  }
};

// OMPL's RRT*, informed RRT* or BIT*, for the planner option `budget_s`
// (default 1 s).
class OmplPlanner final : public GlobalPlanner {
 public:
  explicit OmplPlanner(SamplingPlanner which) : which_(which) {}

  PlanResult plan(const mission::Mission& mission, const PlanOptions& options, const optim::Termination& termination,
                  const optim::ProgressFn&) const override {
    const auto& ps = mission.planner;
    RrtStarOptions o;
    o.planner = which_;
    o.seed = ps.seed;
    for (const auto& [key, value] : ps.params) {
      if (key == "budget_s" && value > 0 && value <= mission::limits::kMaxDeadlineS)
        o.budget_s = value;
      else if (key == "range_m" && value >= 0)
        o.range_m = value;
      else if (key == "max_iterations" && value >= 0 && value == std::floor(value))
        o.max_iterations = static_cast<std::uint64_t>(value);
      else
        throw std::invalid_argument("rrtstar: unknown or bad option '" + key +
                                    "' (known: budget_s in (0, 86400], range_m >= 0, max_iterations >= 0 whole)");
    }
    const double weight = options.energy_ignored ? 0.0 : mission.weights.energy;
    const auto rrt = plan_rrtstar(mission, o, weight, termination);
    PlanResult r;
    r.algorithm = ps.algorithm;
    r.seed = ps.seed;
    r.islands = 1;
    r.energy_ignored = options.energy_ignored;
    r.wall_time_s = rrt.planning_time_s;
    // A first solution only for a path found: comparison.hpp reads "none" from it.
    r.time_to_first_solution_s = rrt.solved ? rrt.time_to_first_solution_s : -1;
    r.stop = termination.check();
    const cost::CostModel cost(mission, weight);
    if (rrt.solved) {
      const ScoredPath flown = as_flown(mission, cost, {0, rrt.path, rrt.cost, rrt.speeds});
      r.path = flown.path;
      r.speeds = flown.speeds;
      r.cost = flown.cost;
      r.merged_waypoints = flown.merged_waypoints;
    } else {  // no path: report the straight line, scored, as infeasible
      r.path = {mission.start, mission.goal};
      r.cost = cost.breakdown(r.path);
      r.cost.feasible = false;
    }
    return r;
  }

 private:
  SamplingPlanner which_;
};

}  // namespace

std::unique_ptr<GlobalPlanner> make_planner(const std::string& algorithm) {
  if (algorithm == kRrtStar) return std::make_unique<OmplPlanner>(SamplingPlanner::rrt_star);
  if (algorithm == kInformedRrtStar) return std::make_unique<OmplPlanner>(SamplingPlanner::informed_rrt_star);
  if (algorithm == kBitStar) return std::make_unique<OmplPlanner>(SamplingPlanner::bit_star);
  if (!optim::find_algorithm(algorithm)) throw std::invalid_argument("unknown algorithm '" + algorithm + "'");
  return std::make_unique<SwarmPlanner>();
}

}  // namespace uavplan::planning
