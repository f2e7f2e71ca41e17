#pragma once
// The path as a table of waypoints, the way an operator checks it against
// the GCS: position, the three altitudes a GCS may show, each leg's length,
// speed and time. One computation for the report, the plots and --json.
#include <optional>
#include <string>
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::cli {

struct WaypointRow {
  std::string name;                      ///< start, W1 .. WN, goal (the names of the KML and the plots)
  Vec3 enu = Vec3::Zero();               ///< the planned position, ENU metres
  std::optional<geodesy::Geodetic> geo;  ///< lat, lon, AMSL; for missions with a geodetic reference
  double agl_m = 0;                      ///< above the terrain under it
  double above_home_m = 0;               ///< above the ground at the start: the altitude in mission.waypoints
  double leg_m = 0;                      ///< length of the leg that ends here (0 at the start)
  double leg_speed_mps = 0;              ///< the speed that leg is flown at
  double leg_s = 0;                      ///< its flight time
  double distance_m = 0;                 ///< along the path from the start
  double time_s = 0;                     ///< flight time from the start
};

/// One row per waypoint of `path` flown at `speeds` (one per leg, as a plan
/// gives them; empty: the cruise speed): each leg's speed after the climb
/// and descent caps, and its time from the flight profile (cost-model.md 4c;
/// length / speed under the paper model).
/// `holds_s` (one per point, or empty): the seconds hovered at each point
/// (a sortie's visit points), in the times that follow it.
std::vector<WaypointRow> waypoint_table(const mission::Mission& mission, const Path& path,
                                        const std::vector<double>& speeds = {},
                                        const std::vector<double>& holds_s = {});

/// The path's length as the vehicle flies it, "73.28 m", and where rounding
/// the corners makes that differ from the straight lines through the
/// waypoints (the table's leg and distance columns, the GeoJSON path) by
/// 1 cm or more, that one too: "73.28 m as flown (73.40 m through the waypoints)".
std::string length_as_flown(const Path& path, double flown_m);

}  // namespace uavplan::cli
