#pragma once
// The flight a vehicle file makes ArduCopter fly (issue 28): every MAVLink
// command a GCS may add is read as ArduCopter runs it (ArduCopter 4.x's
// mode_auto and AP_Mission, read as facts), into what a flight model takes:
// the points flown through, the speed commanded on each segment, where the
// vehicle stops and how long it holds, and how the mission ends. A command
// whose flight cannot be scored is refused naming its row; nothing is
// skipped silently.
#include <optional>
#include <string>
#include <vector>

#include "uavplan/geometry/vec.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::io {

/// How the mission ends: NAV_LAND at its last point, or RETURN_TO_LAUNCH
/// (the climb, the way home and the loiter above it are in the path; the
/// descent at the end is the landing, as LAND's).
enum class MissionEnd { land, return_to_launch };

struct VehicleMission {
  /// From the take-off point (above home at the TAKEOFF altitude: ArduCopter
  /// ignores TAKEOFF's position) through every point the vehicle flies to,
  /// DO_JUMP loops unrolled, to the point it lands from.
  Path path;
  /// Per segment: the horizontal speed in force on it (DO_CHANGE_SPEED's,
  /// or on RTL's legs WPNAV_SPEED, the mission's cruise speed; nullopt:
  /// none given yet, WPNAV_SPEED too).
  std::vector<std::optional<double>> commanded;
  /// Per point: seconds the vehicle hovers there (a waypoint's hold,
  /// LOITER_TIME, NAV_DELAY, RTL's loiter above home).
  std::vector<double> hold_s;
  /// Per point: the vehicle comes to rest there (a hold, a LOITER_TIME, and
  /// every waypoint ArduCopter does not pass through: before LAND, RTL or
  /// TAKEOFF; the first and the last point).
  std::vector<bool> stop;
  /// Per point: where it came from ("line 7, item 5, NAV_WAYPOINT").
  std::vector<std::string> source;
  MissionEnd end = MissionEnd::land;
  std::string end_source;          ///< the row of the LAND or RTL, or "the last item" when the file has neither
  std::vector<std::string> notes;  ///< what the reading assumed (RTL's parameters), for the warnings
};

/// ArduCopter's RTL parameters, their defaults (the file does not hold
/// them): RTL_ALT, RTL_CONE_SLOPE, RTL_CLIMB_MIN and RTL_LOIT_TIME.
struct RtlParameters {
  double alt_m = 15;
  double cone_slope = 3;
  double climb_min_m = 0;
  double loiter_s = 5;
};

/// Reads a Mission Planner .waypoints or a QGroundControl .plan (`text`,
/// already read from `file`) in `mission`'s frame. Throws
/// std::runtime_error naming the file, the row and the command for anything
/// that cannot be scored: spline waypoints, RTL before the end, loiters
/// without end or in circles, DO_JUMP for ever or past the point limit,
/// changes of home, mode, climb or descent speed, unknown commands.
VehicleMission read_vehicle_mission(const mission::Mission& mission, const std::string& file, const std::string& text,
                                    const RtlParameters& rtl = {});

}  // namespace uavplan::io
