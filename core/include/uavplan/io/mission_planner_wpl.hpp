#pragma once
// ArduPilot Mission Planner's waypoint file (QGC WPL 110).
#include <string>
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::io {

/// Home row (start on the ground, AMSL), TAKEOFF to the start altitude, one
/// NAV_WAYPOINT per waypoint after the start (goal included), LAND at the
/// goal; a DO_CHANGE_SPEED before a waypoint wherever the horizontal speed
/// of the segment to it changes (speed_commands.hpp). Altitudes of all but
/// the home row are relative to home. `speeds_mps`: each segment's speed
/// after the caps (CostBreakdown::speeds_mps).
/// Needs a geodetic mission (throws std::invalid_argument otherwise).
std::string to_qgc_wpl(const mission::Mission& mission, const Path& path, const std::vector<double>& speeds_mps);

/// How a file of several legs flies (planning/mission_legs.hpp): a hold at
/// each point (seconds, one per point or empty; > 0 stops the vehicle
/// there: NAV_WAYPOINT's param 1, whole seconds). A flight that comes back
/// to where it began ends with LAND too, not RTL: RTL first climbs to
/// RTL_ALT (or its cone's height above home), out of an orchard's band.
struct WaypointFileOptions {
  std::vector<double> holds_s;
};
std::string to_qgc_wpl(const mission::Mission& mission, const Path& path, const std::vector<double>& speeds_mps,
                       const WaypointFileOptions& options);
/// The same at the mission's cruise speed.
std::string to_qgc_wpl(const mission::Mission& mission, const Path& path);

/// The item number Mission Planner and QGroundControl show for each point of
/// the path in the file to_qgc_wpl writes: the start is the NAV_TAKEOFF
/// (1), each later point its NAV_WAYPOINT, counted past the DO_CHANGE_SPEED
/// items before it. So a message can name "item 5", as the GCS lists it.
std::vector<int> mission_item_numbers(const Path& path, const std::vector<double>& speeds_mps);

}  // namespace uavplan::io
