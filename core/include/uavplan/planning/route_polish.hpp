#pragma once
// The tangent routes themselves as candidates for the result (issue 29).
// The swarm's objective keeps kTrackingAllowanceM (0.15 m) beyond r + r_safe
// on a coarse polyline of its flight, which on a map that wraps many trees
// (an orchard block threaded diagonally, a slalom's gate ends) costs more
// than 1 % over the exact optimum, and its seeds (corners on the circles)
// start inside that allowance: the swarm drifts to a longer way. Here the
// shortest route of the real world, at a few distances beyond r + r_safe,
// is flown by the full ArduCopter model, its segments pushed out where the
// flight comes closer than `floor_m`; the best of those has its corners
// pulled toward their neighbours' middle while the flight keeps the floor;
// and each is taken when it is flyable, keeps `floor_m` and costs less than
// the swarm's best.
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/selection.hpp"

namespace uavplan::planning {

/// The least clearance beyond r + r_safe a route candidate's flight keeps:
/// the search's own tracking allowance. Not the model's mean worst gap to the
/// SITL flights (0.103 m): SITL tracked the path to 0.07-0.16 m p95 across
/// track, and a plan whose real flight enters r + r_safe breaks rule 1
/// (0.10 m met the 1.01 quality bar on slaloms and orchard blocks; 0.15 m
/// trades about half a percent of length for that room).
inline constexpr double kRouteCandidateClearanceM = cost::CostModel::kTrackingAllowanceM;

/// Maps with more trees than this get no route candidates (their routes take
/// up to a second a set, and the corridor method is only near-optimal).
inline constexpr std::size_t kRouteCandidateTreeLimit = 1500;

/// The shortest routes of `mission` (the real world) as flown candidates
/// whose flight keeps at least `floor_m` beyond r + r_safe, scored by
/// `cost`, each labelled `island` (finish_swarm: the best island's, which
/// it stands in for). Empty unless the planner option
/// `route_candidates` is 1 (the default preset), or when none keeps the floor.
std::vector<ScoredPath> route_candidates(const mission::Mission& mission, const cost::CostModel& cost, int island,
                                         double floor_m);

}  // namespace uavplan::planning
