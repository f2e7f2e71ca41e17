#pragma once
// The formats GCS users work in, written next to result.json for every
// flyable plan of a mission with a geodetic reference:
// - QGroundControl `.plan` (JSON): the mission items of mission.waypoints,
//   the planned home, and a geofence (the area polygon as an inclusion, each
//   tree as an exclusion circle of r + r_safe);
// - KML for Google Earth: the path (altitudeMode absolute, AMSL), the area
//   and the trees;
// - GeoJSON for QGIS (RFC 7946, lon/lat/AMSL): area, trees, path and waypoints.
#include <string>

#include "uavplan/mission/mission.hpp"

namespace uavplan::io {

/// `text` made safe for XML (and HTML) content and attribute values: the
/// five special characters escaped, control characters but tab and newline
/// replaced by spaces.
std::string xml_escape(const std::string& text);

/// Throws std::invalid_argument for a mission without a geodetic reference.
std::string to_qgc_plan(const mission::Mission& mission, const Path& path);
std::string to_kml(const mission::Mission& mission, const Path& path);
std::string to_geojson(const mission::Mission& mission, const Path& path);

/// A path read back from a vehicle file (.waypoints or .plan), in the
/// mission's ENU frame: the take-off point at its altitude, then every
/// NAV_WAYPOINT. Throws std::runtime_error naming the file and the row.
Path read_vehicle_file(const mission::Mission& mission, const std::string& file, const std::string& text);

}  // namespace uavplan::io
