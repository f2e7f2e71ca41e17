#pragma once
// The formats GCS users work in, written next to result.json for every
// flyable plan of a mission with a geodetic reference:
// - QGroundControl `.plan` (JSON): the mission items of mission.waypoints,
//   the planned home, and a geofence (the area polygon as an inclusion, each
//   tree as an exclusion circle of r + r_safe);
// (KML and GeoJSON: gis_layers.hpp.)
#include <optional>
#include <string>
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::io {

/// `text` made safe for XML (and HTML) content and attribute values: the
/// five special characters escaped, control characters but tab and newline
/// replaced by spaces.
std::string xml_escape(const std::string& text);

/// Throws std::invalid_argument for a mission without a geodetic reference.
/// `speeds_mps` and `leg_time_s` as in CostBreakdown: the DO_CHANGE_SPEED
/// items (speed_commands.hpp), cruiseSpeed (the first), and each leg's time
/// under the plan's "uavplan" key.
std::string to_qgc_plan(const mission::Mission& mission, const Path& path, const std::vector<double>& speeds_mps,
                        const std::vector<double>& leg_time_s);
/// The same at the mission's cruise speed.
std::string to_qgc_plan(const mission::Mission& mission, const Path& path);

// Reading a vehicle file back: vehicle_mission.hpp.

}  // namespace uavplan::io
