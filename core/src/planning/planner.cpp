#include "uavplan/planning/planner.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/flight_repair.hpp"
#include "uavplan/planning/path_problem.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/reference_routes.hpp"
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

namespace {
double seed_share(const mission::Mission& m) {
  const auto it = m.planner.params.find("seed_routes");
  return it == m.planner.params.end() ? 0.0 : it->second;
}
}  // namespace

bool needs_routes(const mission::Mission& mission) { return mission.planner.waypoints == 0 || seed_share(mission) > 0; }

optim::SwarmSettings swarm_settings(const mission::Mission& mission, int waypoints,
                                    const std::vector<ReferenceRoute>* known) {
  optim::SwarmSettings s = swarm_settings(mission.planner);
  const auto& params = mission.planner.params;
  const double share = seed_share(mission);
  if (share <= 0) return s;
  const double jitter = params.count("seed_jitter_m") ? params.at("seed_jitter_m") : 0.3;
  // Checked before anything is allocated (seed_routes = 1e15 would ask for
  // terabytes before the algorithm's own check).
  if (!(share <= 1)) throw std::invalid_argument("seed_routes: expected 0..1 (a share of the particles)");
  if (!(jitter >= 0 && jitter <= 100)) throw std::invalid_argument("seed_jitter_m: expected 0..100 m");
  const std::vector<ReferenceRoute> computed = known ? std::vector<ReferenceRoute>{} : reference_routes(mission);
  const auto& routes = known ? *known : computed;
  if (routes.empty()) return s;
  const auto count = static_cast<std::size_t>(std::lround(share * static_cast<double>(s.particles)));
  const auto& area = mission.world.area;
  std::mt19937_64 rng(mission.planner.seed ^ 0x5eed5eedULL);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < count; ++i) {
    std::vector<double> x = route_to_decision(routes[i % routes.size()], waypoints);
    if (i >= routes.size())  // the routes themselves, then jittered copies
      for (std::size_t d = 0; d < x.size(); ++d) x[d] += (d % 3 == 2 ? 0.3 : 1.0) * jitter * u(rng);
    for (std::size_t d = 0; d < x.size(); d += 3) {
      x[d] = std::clamp(x[d], area.x_min_m, area.x_max_m);
      x[d + 1] = std::clamp(x[d + 1], area.y_min_m, area.y_max_m);
      x[d + 2] = std::clamp(x[d + 2], 0.0, area.height_m);
    }
    s.seeds.push_back(std::move(x));
  }
  return s;
}

std::vector<ReferenceRoute> seeding_routes(const mission::Mission& mission) {
  return searched_mission(mission, true).routes;
}

int resolved_waypoints(const mission::Mission& mission, const std::vector<ReferenceRoute>* routes) {
  if (mission.planner.waypoints > 0) return mission.planner.waypoints;
  // At most what the swarms may allocate, known before they are.
  const int most = mission::limits::max_waypoints(mission.planner.islands, mission.planner.particles);
  return waypoints_for(routes ? *routes : seeding_routes(mission), most).value_or(std::min(10, std::max(3, most)));
}

island::MigrationPolicy migration_policy(const mission::PlannerSettings& planner) {
  return {planner.migration.interval, planner.migration.migrants,
          std::chrono::milliseconds(planner.migration.timeout_ms)};
}

bool is_sampling_planner(const std::string& a) { return a == kRrtStar || a == kInformedRrtStar || a == kBitStar; }

namespace {

PlanResult plan_with_rrtstar(const mission::Mission& mission, const PlanOptions& options,
                             const optim::Termination& termination) {
  const auto& ps = mission.planner;
  RrtStarOptions o;
  o.planner = ps.algorithm == kBitStar           ? SamplingPlanner::bit_star
              : ps.algorithm == kInformedRrtStar ? SamplingPlanner::informed_rrt_star
                                                 : SamplingPlanner::rrt_star;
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
  const auto rrt = plan_rrtstar(mission, o, options.energy_ignored ? 0.0 : mission.weights.energy, termination);
  PlanResult r;
  r.algorithm = ps.algorithm;
  r.seed = ps.seed;
  r.islands = 1;
  r.energy_ignored = options.energy_ignored;
  r.wall_time_s = rrt.planning_time_s;
  // A first solution only for a path found: comparison.hpp reads "none" from it.
  r.time_to_first_solution_s = rrt.solved ? rrt.time_to_first_solution_s : -1;
  r.stop = termination.check();
  if (rrt.solved) {
    const cost::CostModel cost(mission, options.energy_ignored ? 0.0 : mission.weights.energy);
    ScoredPath tree_path{0, rrt.path, rrt.cost, rrt.speeds};
    const ScoredPath flown = as_flown(mission, cost, tree_path);
    r.path = flown.path;
    r.speeds = flown.speeds;
    r.cost = flown.cost;
    r.merged_waypoints = flown.merged_waypoints;
  } else {  // no path: report the straight line, scored, as infeasible
    r.path = {mission.start, mission.goal};
    r.cost = cost::CostModel(mission, options.energy_ignored ? 0.0 : mission.weights.energy).breakdown(r.path);
    r.cost.feasible = false;
  }
  return r;
}

}  // namespace

namespace {
PlanResult plan_swarm(const mission::Mission& mission, const PlanOptions& options,
                      const optim::Termination& termination, const optim::ProgressFn& progress);
}  // namespace

PlanResult plan_mission(const mission::Mission& mission, const PlanOptions& options,
                        const optim::Termination& termination, const optim::ProgressFn& progress) {
  if (is_sampling_planner(mission.planner.algorithm)) return plan_with_rrtstar(mission, options, termination);
  PlanResult first = plan_swarm(mission, options, termination, progress);
  if (planning_margin_m(mission) <= 0 || termination.check() != optim::StopReason::completed) return first;
  const bool unflyable = !first.cost.flyable;
  if (!unflyable && !margin_cost_too_high(mission, first.cost.length_m)) return first;
  // The margin closed the only way, or led the search round a detour that
  // costs more than the margin may: again at the hard radius, in what is
  // left of the deadline.
  PlanResult hard = plan_swarm(without_margin(mission), options, termination, progress);
  hard.margin_dropped = true;
  const std::vector<ScoredPath> both{{0, first.path, first.cost, first.speeds}, {1, hard.path, hard.cost, hard.speeds}};
  const bool keep = unflyable ? select_best(both) == 0 : keep_margin_result(first.cost, hard.cost);
  PlanResult& kept = keep ? first : hard;
  const PlanResult& other = keep ? hard : first;
  kept.wall_time_s += other.wall_time_s;
  kept.evaluations += other.evaluations;
  return kept;
}

mission::Mission without_margin(const mission::Mission& mission) {
  mission::Mission m = mission;
  m.planner.params["margin"] = 0;
  return m;
}

namespace {
PlanResult plan_swarm(const mission::Mission& mission, const PlanOptions& options,
                      const optim::Termination& termination, const optim::ProgressFn& progress) {
  const auto& ps = mission.planner;
  const auto algorithm = optim::find_algorithm(ps.algorithm);
  if (!algorithm) throw std::invalid_argument("unknown algorithm '" + ps.algorithm + "'");

  const double weight = options.energy_ignored ? 0.0 : mission.weights.energy;
  const cost::CostModel cost(mission, weight);
  // The swarm searches with the planning margin (planning_margin.hpp); every
  // path is scored and picked in the real world.
  const SearchedMission searched = searched_mission(mission, needs_routes(mission));
  const cost::CostModel search_cost(searched.mission, weight);
  // The reference routes once: for `waypoints: auto`, the seeds, and to
  // tell at once when no path can exist.
  std::vector<ReferenceRoute> routes;
  if (needs_routes(mission)) {
    routes = searched.routes;
    if (routes.empty())
      if (const auto why = no_route_reason(mission)) throw NoRouteError(*why);
  }
  const int waypoints = resolved_waypoints(mission, &routes);
  const PathProblem problem(searched.mission, search_cost, waypoints);
  const optim::SwarmSettings settings = swarm_settings(searched.mission, waypoints, &routes);
  const island::MigrationPolicy policy = migration_policy(ps);

  const auto began = std::chrono::steady_clock::now();
  const auto run = island::run_archipelago(ps.islands, *algorithm, problem, settings, policy, termination, progress);
  PlanResult r;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  r.algorithm = ps.algorithm;
  r.seed = ps.seed;
  r.islands = ps.islands;
  r.energy_ignored = options.energy_ignored;
  // Every island's best is scored in full (the exact clearance included) and the result
  // picked by the rule the energy estimator uses too.
  std::vector<ScoredPath> scored;
  for (const auto& island : run.islands)
    scored.push_back(score_island_best(cost, island.index, problem.to_path(island.run.best.x.data())));
  const ScoredPath best = finish_plan(mission, cost, scored);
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
}  // namespace

}  // namespace uavplan::planning
