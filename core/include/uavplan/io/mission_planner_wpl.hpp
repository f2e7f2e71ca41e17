#pragma once
// ArduPilot Mission Planner's waypoint file (QGC WPL 110).
#include <string>

#include "uavplan/mission/mission.hpp"

namespace uavplan::io {

/// Home row (start on the ground, AMSL), TAKEOFF to the start altitude, one
/// NAV_WAYPOINT per waypoint after the start (goal included), LAND at the
/// goal. Altitudes of all but the home row are relative to home.
/// Needs a geodetic mission (throws std::invalid_argument otherwise).
std::string to_qgc_wpl(const mission::Mission& mission, const Path& path);

}  // namespace uavplan::io
