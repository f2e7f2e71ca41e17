#pragma once
// A planning margin (issue 15): the swarm searches a world whose trees are
// wider by `vehicle.warn_clearance_m`, so that it keeps that much room beyond
// r + r_safe wherever the map allows. It is a soft cost, not a constraint:
// the collision term of the wider world is only a penalty to the swarm, and
// every path is scored, checked and picked in the real world, so a gap
// narrower than the margin is still flown (and the summary says it grazes)
// when there is no other way. Like Nav2's inflation layer.
#include "uavplan/mission/mission.hpp"

namespace uavplan::planning {

/// The margin the swarm keeps: `vehicle.warn_clearance_m` when the planner
/// option `margin` is 1 (the default preset), else 0.
double planning_margin_m(const mission::Mission& mission);

/// The mission the swarm searches: `mission` with every tree wider by
/// planning_margin_m, or by less where start or goal lies beside it (so that
/// they stay outside). Scoring and the flight checks use `mission` itself.
mission::Mission searched_mission(const mission::Mission& mission);

}  // namespace uavplan::planning
