#pragma once
// The result fields of cost-model.md, with its names.
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

struct CostBreakdown {
  double length_m = 0;
  double J_range = 0;
  double J_safe = 0;
  double J_task = 0;
  double J_area = 0;  ///< section 4b; always 0 for a rectangular field
  double energy_J = 0;
  double J_energy = 0;
  double J_total = 0;
  bool feasible = false;        ///< J_safe == 0, J_task finite, collision_free
  bool collision_free = false;  ///< the exact clearance answer, never the cost terms
  // Section 7: the flight checks. flyable = feasible and all five.
  bool above_terrain = false;
  bool within_band = false;
  bool inside_area = false;
  bool within_limits = false;   ///< airspeed <= airspeed_max in every phase (momentum model)
  bool within_battery = false;  ///< energy_J + takeoff_landing_J <= (1 - reserve) E_max
  bool flyable = false;
  double min_clearance_m = 0;  ///< +inf with no obstacles
  double lowest_agl_m = 0;     ///< the least height above the terrain along the path as flown (0.25 m samples)
  double highest_agl_m = 0;    ///< the greatest
  double flight_time_s = 0;    ///< the profile's duration (paper model: length_m / V)
  double battery_percent = 0;  ///< 100 energy_J / E_max
  /// J: the file's TAKEOFF and LAND at hover power (autopilot: arducopter;
  /// 0 under trapezoid, whose within_battery is cost-model.md 7's path alone)
  double takeoff_landing_J = 0;
  double max_airspeed_mps = 0;  ///< the largest airspeed of the profile (0 for the paper model)
  mission::EnergyModelKind energy_model = mission::EnergyModelKind::momentum;
  mission::Autopilot autopilot = mission::Autopilot::trapezoid;  ///< whose flight the figures are of (4f)
  /// Per vertex of the path (start 0, goal last): when the flown trajectory
  /// passes it, its closest approach; arducopter only (empty otherwise).
  std::vector<double> waypoint_times_s;
  /// Per segment: the fastest the flight goes on it (arducopter only): a
  /// command over it lets the corner blend earlier, and is not flown.
  std::vector<double> peak_speeds_mps;
  bool tilt_limited = false;       ///< arducopter: the tilt limit capped the controller somewhere
  std::vector<double> speeds_mps;  ///< per segment: V_j after the caps, 0 for a zero-length one
  std::vector<double> leg_time_s;  ///< per segment: how long it is flown (beyond the spec's fields)
};

}  // namespace uavplan::cost
