#pragma once
// What a person needs before a path goes to a vehicle: which flight check
// failed and where, in the mission's own frame, and the warnings.
#include <string>
#include <vector>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cli {

/// One line per failed check of cost-model.md section 7 (and the collision
/// and feasibility behind `flyable`): the check, the segment, the position
/// (lat/lon for a geodetic mission) and by how much. Empty when flyable.
std::vector<std::string> flyability_problems(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c);

/// Warnings that do not stop a flight: a clearance under
/// vehicle.warn_clearance_m.
std::vector<std::string> flight_warnings(const mission::Mission& m, const cost::CostBreakdown& c);

/// The path with every inner waypoint closer than `radius` to the one kept
/// before it (or to the goal) dropped: an autopilot counts such a waypoint
/// as reached before it gets there. `merged` gets how many were dropped.
Path merge_close_waypoints(const Path& path, double radius, int& merged);

}  // namespace uavplan::cli
