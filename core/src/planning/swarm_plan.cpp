#include "uavplan/planning/swarm_plan.hpp"

#include <algorithm>
#include <stdexcept>

#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/route_polish.hpp"

namespace uavplan::planning {

namespace {

// Resolves `waypoints: auto` from the routes the swarm is seeded from, and
// says at once when no path can exist.
SwarmPlan resolved(const mission::Mission& mission, SearchedMission searched, bool energy_ignored) {
  SwarmPlan plan;
  plan.mission = mission;
  plan.energy_ignored = energy_ignored;
  plan.waypoints_asked = mission.planner.waypoints;
  if (needs_routes(mission)) {
    plan.seeds = searched.routes;
    if (plan.seeds.empty())
      if (const auto why = no_route_reason(mission)) throw NoRouteError(*why);
  }
  plan.mission.planner.waypoints = resolved_waypoints(mission, &plan.seeds);
  plan.searched = std::move(searched);
  plan.searched.mission.planner.waypoints = plan.mission.planner.waypoints;
  return plan;
}

// prepare_swarm, with the mission's routes at the hard radius when they are
// known already (the hard round's: they were computed to choose the margin).
SwarmPlan prepare(const mission::Mission& mission, bool energy_ignored,
                  const std::optional<std::vector<ReferenceRoute>>& hard_routes) {
  if (!optim::find_algorithm(mission.planner.algorithm))
    throw std::invalid_argument("unknown algorithm '" + mission.planner.algorithm + "'");
  if (hard_routes && planning_margin_m(mission) <= 0 && needs_routes(mission))
    return resolved(mission, {mission, 0.0, *hard_routes, hard_routes}, energy_ignored);
  return resolved(mission, searched_mission(mission, needs_routes(mission)), energy_ignored);
}

}  // namespace

SwarmPlan prepare_swarm(const mission::Mission& mission, bool energy_ignored) {
  return prepare(mission, energy_ignored, std::nullopt);
}

SwarmPlan swarm_plan_from(mission::Mission mission, double margin_m, std::vector<ReferenceRoute> seeds,
                          bool energy_ignored) {
  if (mission.planner.waypoints < 1) throw std::invalid_argument("a prepared plan names its waypoints (1..64)");
  SwarmPlan plan;
  plan.waypoints_asked = mission.planner.waypoints;
  plan.searched = {widened_mission(mission, margin_m), margin_m, seeds, std::nullopt};
  plan.seeds = std::move(seeds);
  plan.mission = std::move(mission);
  plan.energy_ignored = energy_ignored;
  return plan;
}

SwarmSearch::SwarmSearch(const SwarmPlan& plan)
    : algorithm_(optim::find_algorithm(plan.mission.planner.algorithm)),
      cost_(plan.searched.mission, plan.energy_weight()),
      problem_(plan.searched.mission, cost_, plan.mission.planner.waypoints),
      settings_(swarm_settings(plan.searched.mission, plan.mission.planner.waypoints, &plan.seeds)),
      policy_(migration_policy(plan.mission.planner)) {
  if (!algorithm_) throw std::invalid_argument("unknown algorithm '" + plan.mission.planner.algorithm + "'");
}

ScoredPath finish_swarm(const SwarmPlan& plan, const std::vector<IslandBest>& bests) {
  if (bests.empty()) throw std::invalid_argument("finish_swarm: no island answered");
  // Every island's best is scored in full (the exact clearance included)
  // in the real world, and the result picked by one rule.
  const cost::CostModel cost(plan.mission, plan.energy_weight());
  const PathProblem problem(plan.mission, cost, plan.mission.planner.waypoints);
  std::vector<ScoredPath> scored;
  scored.reserve(bests.size());
  for (const auto& [island, x] : bests) {
    if (x.size() != problem.dimension()) throw std::invalid_argument("finish_swarm: a best of the wrong dimension");
    scored.push_back(score_island_best(cost, island, problem.to_path(x.data())));
  }
  // The shortest routes flown as they are, where they beat the swarm
  // (route_polish.hpp): kept as far out as the planning margin this plan
  // kept, and never closer than kRouteCandidateClearanceM; not in the hard
  // round, whose swarm the margin's result is weighed against. Each is
  // labelled with the best island's index, which it stands in for (the
  // estimator credits that island's member).
  if (!plan.is_hard_round) {
    const double floor_m = std::max(kRouteCandidateClearanceM, plan.searched.margin_m);
    const int island = scored[select_best(scored)].island;
    for (auto& c : route_candidates(plan.mission, cost, island, floor_m)) scored.push_back(std::move(c));
  }
  return finish_plan(plan.mission, cost, scored);
}

bool needs_hard_round(const SwarmPlan& plan, const cost::CostBreakdown& first) {
  if (planning_margin_m(plan.mission) <= 0) return false;
  const auto* hard = plan.searched.hard_routes ? &*plan.searched.hard_routes : nullptr;
  return !first.flyable || margin_cost_too_high(plan.mission, first.length_m, hard);
}

SwarmPlan hard_round(const SwarmPlan& plan) {
  mission::Mission m = without_margin(plan.mission);
  m.planner.waypoints = plan.waypoints_asked;
  SwarmPlan hard = prepare(m, plan.energy_ignored, plan.searched.hard_routes);
  hard.is_hard_round = true;
  return hard;
}

bool keep_first_round(const ScoredPath& first, const ScoredPath& hard) {
  if (first.cost.flyable) return keep_margin_result(first.cost, hard.cost);
  // Not flyable with the margin: the better of the two by select_best's rule.
  const std::vector<ScoredPath> both{{0, first.path, first.cost, first.speeds}, {1, hard.path, hard.cost, hard.speeds}};
  return select_best(both) == 0;
}

}  // namespace uavplan::planning
