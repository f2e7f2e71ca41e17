#include "uavplan/planning/planner.hpp"

#include <stdexcept>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/path_problem.hpp"

namespace uavplan::planning {

PlanResult plan_mission(const mission::Mission& mission, const PlanOptions& options,
                        const optim::Termination& termination, const optim::ProgressFn& progress) {
  const auto& ps = mission.planner;
  const auto algorithm = optim::find_algorithm(ps.algorithm);
  if (!algorithm) throw std::invalid_argument("unknown algorithm '" + ps.algorithm + "'");

  const cost::CostModel cost(mission, options.energy_ignored ? 0.0 : mission.weights.energy);
  const PathProblem problem(mission, cost, ps.waypoints);
  optim::SwarmSettings settings;
  settings.particles = static_cast<std::size_t>(ps.particles);
  settings.iterations = ps.iterations;
  settings.seed = ps.seed;
  settings.params = ps.params;
  const island::MigrationPolicy policy{ps.migration.interval, ps.migration.migrants,
                                       std::chrono::milliseconds(ps.migration.timeout_ms)};

  const auto began = std::chrono::steady_clock::now();
  const auto run = island::run_archipelago(ps.islands, *algorithm, problem, settings, policy, termination, progress);
  PlanResult r;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  r.algorithm = ps.algorithm;
  r.seed = ps.seed;
  r.islands = ps.islands;
  r.best_island = run.best_island;
  r.energy_ignored = options.energy_ignored;
  r.path = problem.to_path(run.best.x.data());
  r.cost = cost.breakdown(r.path);
  r.min_clearance_m = cost.clearance().min_clearance_m(r.path);
  r.convergence = run.convergence;
  r.evaluations = run.evaluations;
  r.stop = run.stop;
  return r;
}

}  // namespace uavplan::planning
