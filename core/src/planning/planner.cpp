#include "uavplan/planning/planner.hpp"

#include <cmath>
#include <stdexcept>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/path_problem.hpp"
#include "uavplan/planning/rrtstar.hpp"
#include "uavplan/planning/selection.hpp"

namespace uavplan::planning {

optim::SwarmSettings swarm_settings(const mission::PlannerSettings& planner) {
  optim::SwarmSettings s;
  s.particles = static_cast<std::size_t>(planner.particles);
  s.iterations = planner.iterations;
  s.seed = planner.seed;
  s.params = planner.params;
  return s;
}

island::MigrationPolicy migration_policy(const mission::PlannerSettings& planner) {
  return {planner.migration.interval, planner.migration.migrants,
          std::chrono::milliseconds(planner.migration.timeout_ms)};
}

namespace {

PlanResult plan_with_rrtstar(const mission::Mission& mission, const PlanOptions& options,
                             const optim::Termination& termination) {
  const auto& ps = mission.planner;
  RrtStarOptions o;
  o.seed = ps.seed;
  for (const auto& [key, value] : ps.params) {
    if (key == "budget_s" && value > 0)
      o.budget_s = value;
    else if (key == "range_m" && value >= 0)
      o.range_m = value;
    else if (key == "max_iterations" && value >= 0 && value == std::floor(value))
      o.max_iterations = static_cast<std::uint64_t>(value);
    else
      throw std::invalid_argument("rrtstar: unknown or bad option '" + key +
                                  "' (known: budget_s > 0, range_m >= 0, max_iterations >= 0 whole)");
  }
  const auto rrt = plan_rrtstar(mission, o, options.energy_ignored ? 0.0 : mission.weights.energy, termination);
  PlanResult r;
  r.algorithm = kRrtStar;
  r.seed = ps.seed;
  r.islands = 1;
  r.energy_ignored = options.energy_ignored;
  r.wall_time_s = rrt.planning_time_s;
  r.time_to_first_solution_s = rrt.time_to_first_solution_s;
  r.stop = termination.check();
  if (rrt.solved) {
    r.path = rrt.path;
    r.cost = rrt.cost;
  } else {  // no path: report the straight line, scored, as infeasible
    r.path = {mission.start, mission.goal};
    r.cost = cost::CostModel(mission, options.energy_ignored ? 0.0 : mission.weights.energy).breakdown(r.path);
    r.cost.feasible = false;
  }
  return r;
}

}  // namespace

PlanResult plan_mission(const mission::Mission& mission, const PlanOptions& options,
                        const optim::Termination& termination, const optim::ProgressFn& progress) {
  const auto& ps = mission.planner;
  if (ps.algorithm == kRrtStar) return plan_with_rrtstar(mission, options, termination);
  const auto algorithm = optim::find_algorithm(ps.algorithm);
  if (!algorithm) throw std::invalid_argument("unknown algorithm '" + ps.algorithm + "'");

  const cost::CostModel cost(mission, options.energy_ignored ? 0.0 : mission.weights.energy);
  const PathProblem problem(mission, cost, ps.waypoints);
  const optim::SwarmSettings settings = swarm_settings(ps);
  const island::MigrationPolicy policy = migration_policy(ps);

  const auto began = std::chrono::steady_clock::now();
  const auto run = island::run_archipelago(ps.islands, *algorithm, problem, settings, policy, termination, progress);
  PlanResult r;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  r.algorithm = ps.algorithm;
  r.seed = ps.seed;
  r.islands = ps.islands;
  r.energy_ignored = options.energy_ignored;
  // Every island's best is scored in full (FCL included) and the result
  // picked by the rule the energy estimator uses too.
  std::vector<ScoredPath> scored;
  for (const auto& island : run.islands) {
    Path path = problem.to_path(island.run.best.x.data());
    scored.push_back({island.index, path, cost.breakdown(path)});
  }
  const ScoredPath& best = scored[select_best(scored)];
  r.best_island = best.island;
  r.path = best.path;
  r.cost = best.cost;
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

}  // namespace uavplan::planning
