#pragma once
// The plan pipeline of the swarms, in one place (issue 32): what a request is
// made of, prepared once (in this process by the swarm planner, in the pool
// by the energy estimator, which sends it to every member), what every island
// searches, and how the islands' bests become the result. In process and in
// the pool the same functions run, so both give the same answer.
#include <memory>
#include <utility>
#include <vector>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/island/island.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/optim/algorithm.hpp"
#include "uavplan/planning/path_problem.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/planning/selection.hpp"

namespace uavplan::planning {

/// One round of a swarm plan, routes computed.
struct SwarmPlan {
  mission::Mission mission;           ///< the real world; `planner.waypoints` resolved (never auto)
  SearchedMission searched;           ///< the world the swarm searches (the planning margin), its seeding routes
  std::vector<ReferenceRoute> seeds;  ///< the routes the swarm is seeded from (empty: the options ask for none)
  bool energy_ignored = false;        ///< p_energy = 0 (E_total still reported)
  int waypoints_asked = 0;            ///< the mission's planner.waypoints (0: auto), for the hard round
  /// The hard round after a round with the margin: it gets no route
  /// candidates (route_polish.hpp), so that keep_first_round weighs the
  /// margin against the swarm at the hard radius, as without them.
  bool is_hard_round = false;
  [[nodiscard]] double energy_weight() const { return energy_ignored ? 0.0 : mission.weights.energy; }
};

/// The plan of `mission` (a swarm algorithm's): its routes computed once,
/// when `waypoints: auto`, the seeds or the planning margin need them.
/// Throws NoRouteError (planner.hpp) when they show that no path can exist,
/// std::invalid_argument for an unknown algorithm or bad seeding options.
SwarmPlan prepare_swarm(const mission::Mission& mission, bool energy_ignored);

/// The same plan from what prepare_swarm chose (a pool member's, from the
/// estimator's assignment): the margin kept and the seeding routes, and
/// `mission` with its waypoints resolved. Computes no route.
SwarmPlan swarm_plan_from(mission::Mission mission, double margin_m, std::vector<ReferenceRoute> seeds,
                          bool energy_ignored);

/// What every island of a plan searches: the problem in the searched world,
/// the swarm settings (seeds included) and the migration policy. One per plan
/// and process, shared read-only by its islands.
class SwarmSearch {
 public:
  explicit SwarmSearch(const SwarmPlan& plan);
  SwarmSearch(const SwarmSearch&) = delete;
  SwarmSearch& operator=(const SwarmSearch&) = delete;

  [[nodiscard]] const optim::Algorithm& algorithm() const { return *algorithm_; }
  [[nodiscard]] const PathProblem& problem() const { return problem_; }
  [[nodiscard]] const optim::SwarmSettings& settings() const { return settings_; }
  [[nodiscard]] const island::MigrationPolicy& policy() const { return policy_; }

 private:
  std::shared_ptr<const optim::Algorithm> algorithm_;
  cost::CostModel cost_;  ///< of the searched world; problem_ refers to it
  PathProblem problem_;
  optim::SwarmSettings settings_;
  island::MigrationPolicy policy_;
};

/// An island's final best: its index and decision vector.
using IslandBest = std::pair<int, std::vector<double>>;

/// The result from the islands' bests (at least one), scored, chosen and
/// finished in the real world (finish_plan).
ScoredPath finish_swarm(const SwarmPlan& plan, const std::vector<IslandBest>& bests);

/// The planning margin's fallback, decided here for every swarm plan (in
/// process and in the estimator): whether `first`, planned with the margin,
/// must be planned again at the hard radius: it is not flyable, or the
/// margin led the swarm round a detour (margin_cost_too_high).
bool needs_hard_round(const SwarmPlan& plan, const cost::CostBreakdown& first);
/// The round at the hard radius (planner option margin = 0).
SwarmPlan hard_round(const SwarmPlan& plan);
/// Of the two rounds, whether the first (the margin's) is kept.
bool keep_first_round(const ScoredPath& first, const ScoredPath& hard);

}  // namespace uavplan::planning
