#pragma once
// A waypoint acceptance radius (PX4's NAV_ACC_RAD, the mission's
// `vehicle.acceptance_radius_m`): a waypoint closer than that to the one
// before is reached as soon as the vehicle arrives at the one before, so it
// turns for the next at once. What is flown is the path with such waypoints
// merged, and that is the path the planner scores and picks (issue 15: a
// near-optimal path with two points a few cm apart at a tight corner clipped
// a tree once merged after planning). ArduCopter 4.x has no such radius for
// a waypoint it flies through: a "fast" waypoint is done when the S-curve's
// target reaches it (AC_WPNav::advance_wp_target_along_track), however
// short the leg, so the default radius is 0 and nothing is merged.
#include <cstddef>

#include "uavplan/geometry/vec.hpp"

namespace uavplan::planning {

struct AcceptedPath {
  Path path;
  int merged = 0;  ///< waypoints dropped
};

/// Which of two close waypoints stays.
enum class KeepWaypoint { earlier, later };

/// Inner waypoints closer than `radius` to their kept neighbour (the one
/// before, or for `later` the one after) or to the far end of the path
/// dropped. Start and goal always stay; `radius <= 0` keeps every point.
AcceptedPath merge_within_acceptance(const Path& path, double radius, KeepWaypoint keep = KeepWaypoint::earlier);

/// The same (`earlier`) in place on `count` points; returns how many are
/// left. The swarm's objective scores what this leaves, so the optimiser
/// works on the path that is flown and collapsing spare waypoints is free.
std::size_t merge_within_acceptance(Vec3* points, std::size_t count, double radius);

}  // namespace uavplan::planning
