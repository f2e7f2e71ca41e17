#pragma once
// A planning margin (issue 15): the swarm searches a world whose trees are
// wider by `vehicle.warn_clearance_m`, so that it keeps that much room beyond
// r + r_safe wherever the map allows. It is a soft cost, not a constraint:
// the collision term of the wider world is only a penalty to the swarm, and
// every path is scored, checked and picked in the real world, so a gap
// narrower than the margin is still flown (and the summary says it grazes)
// when there is no other way. Like Nav2's inflation layer.
//
// And it is bought only where it is cheap: the margin may make the shortest
// route at most kMarginRouteBudget longer than at the hard radius. Where the
// whole margin costs more (a slalom of narrow gates: 22 %), the swarm keeps
// the widest margin that costs no more, to 1 cm.
#include <optional>
#include <vector>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/reference_routes.hpp"

namespace uavplan::planning {

/// What the margin may cost: the shortest route this much longer (0.6 %).
inline constexpr double kMarginRouteBudget = 0.006;

/// The share of planner.deadline_s the routes (and the margin's
/// bisection) may take before the search; on a map of thousands of trees a
/// set of routes takes up to a second.
inline constexpr double kRouteShare = 0.3;

/// The margin asked for: `vehicle.warn_clearance_m` when the planner
/// option `margin` is 1 (the default preset), else 0.
double planning_margin_m(const mission::Mission& mission);

/// What the swarm searches.
struct SearchedMission {
  mission::Mission mission;            ///< the trees wider by margin_m (less where start or goal lies beside one)
  double margin_m = 0;                 ///< the margin kept: asked for, or less where it costs over the budget
  std::vector<ReferenceRoute> routes;  ///< the seeding routes: of `mission`, else of the real world
  /// The routes at the hard radius, when choosing the margin needed them
  /// (margin_cost_too_high and the hard round take them from here).
  std::optional<std::vector<ReferenceRoute>> hard_routes;
};

/// `mission` with its trees wider by `margin_m` (less beside start or goal):
/// what searched_mission searches once it has chosen the margin.
mission::Mission widened_mission(const mission::Mission& mission, double margin_m);

/// The mission the swarm searches, with its seeding routes when
/// `with_routes` (they are computed anyway when a margin is asked for).
/// Scoring and the flight checks use the real mission.
SearchedMission searched_mission(const mission::Mission& mission, bool with_routes);

/// Whether a path planned with the margin came out longer than the margin
/// may make it: over (1 + 2 kMarginRouteBudget) x the shortest route at the
/// hard radius (the wider trees led the swarm round a detour). The caller
/// then plans again at the hard radius, and keep_margin_result decides.
/// `hard_routes`: the mission's routes at the hard radius, if known (else
/// computed here when the length needs them).
bool margin_cost_too_high(const mission::Mission& mission, double flown_length_m,
                          const std::vector<ReferenceRoute>* hard_routes = nullptr);

/// Of a plan with the margin and one at the hard radius: the margin's, unless
/// it is not flyable where the other is, or the other's J is lower by more
/// than kMarginRouteBudget.
bool keep_margin_result(const cost::CostBreakdown& with_margin, const cost::CostBreakdown& hard);

}  // namespace uavplan::planning
