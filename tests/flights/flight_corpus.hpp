#pragma once
// The ArduCopter SITL flights of tests/data/flights (and of any folder laid
// out like it, see its README.md): each flight's waypoint file, the
// parameters it was flown with, the true track, and how the model's flight
// of the same file compares with it.
#include <optional>
#include <string>
#include <vector>

#include "uavplan/autopilot/arducopter_flight.hpp"
#include "uavplan/geometry/vec.hpp"

namespace uavplan::flights {

struct FlownPoint {
  double t = 0;
  Vec3 position = Vec3::Zero();  ///< ENU of home, up above home
};

struct Flight {
  std::string name;
  double home_lat = 0, home_lon = 0, home_alt = 0;
  autopilot::WaypointMission mission;  ///< in the autopilot's frame about home
  std::vector<Vec3> waypoints_enu;     ///< the mission's points in home's ENU (legs.json)
  autopilot::ArduCopterParams params;
  Vec3 wind = Vec3::Zero();      ///< the air's ENU velocity (at SIM_WIND_T_ALT and above)
  double wind_sqrt_below_m = 0;  ///< FlyOptions::wind_sqrt_below_m
  std::vector<FlownPoint> flown;
  double total_time_s = 0;
  std::vector<double> waypoint_times_s;    ///< t_closest_s per NAV_WAYPOINT
  std::vector<double> waypoint_closest_m;  ///< closest_3d_m per NAV_WAYPOINT
  std::vector<double> waypoint_reached_s;  ///< t_reached_ardupilot_s per NAV_WAYPOINT
};

/// The folders given by UAVPLAN_FLIGHTS (colon-separated; each a flight or
/// a folder of flights), else tests/data/flights.
std::vector<std::string> flight_folders(const std::string& default_root);

/// Reads one flight folder. Throws std::runtime_error naming what is wrong.
Flight load_flight(const std::string& folder);

/// The air's density (kg/m^3) in the standard atmosphere.
double isa_density(double altitude_amsl_m);

/// The SITL copter's airframe (`--model +`) flying at that altitude: 3 kg,
/// its drag, its lags.
autopilot::Airframe sitl_airframe(double flight_altitude_amsl_m);
/// The same at the flight's take-off altitude.
autopilot::Airframe sitl_airframe(const Flight& flight);

struct Comparison {
  double model_time_s = 0, flown_time_s = 0;
  double worst_waypoint_dt_s = 0;  ///< |model - flown| closest-approach time, worst waypoint
  std::size_t worst_waypoint = 0;
  double horizontal_m = 0, vertical_m = 0;  ///< the worst distance either way between the paths
  double at_t = 0;                          ///< where (flown clock) the horizontal worst is
  bool windy = false;
  std::vector<double> model_waypoint_times_s, model_closest_m;  ///< per NAV_WAYPOINT
  std::vector<double> model_reached_s;                          ///< when the model counted each waypoint reached
  std::vector<double> model_t;                                  ///< the model's track: times from leaving the start
  std::vector<Vec3> model_track;                                ///< and positions in home's ENU, up above home
};

/// Flies the flight's file with the model and compares.
Comparison compare(const Flight& flight, const autopilot::Airframe& airframe);

}  // namespace uavplan::flights
