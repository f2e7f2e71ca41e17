#pragma once
// The flight ArduCopter 4.x makes of a waypoint mission (cost-model.md 4f,
// docs/autopilot-model.md): its waypoint navigation generates a target,
// its position controller makes the airframe follow it, the airframe's
// drag and tilt limit decide how well. The result is the trajectory in
// time, from rest at the start to rest at the goal.
#include <vector>

#include "uavplan/autopilot/waypoint_navigator.hpp"
#include "uavplan/geometry/vec.hpp"

namespace uavplan::autopilot {

/// The autopilot's parameters the flight depends on, SI units. Defaults:
/// ArduCopter 4.x's.
struct ArduCopterParams {
  NavigationLimits nav;
  double angle_max_deg = 30;  ///< ANGLE_MAX: the tilt limit
  double input_tc_s = 0.15;   ///< ATC_INPUT_TC: the attitude's time constant
  double roll_pitch_accel_max_dss =
      1100;                        ///< ATC_ACCEL_R_MAX, ATC_ACCEL_P_MAX: the lean's angular acceleration, deg/s^2
  double angle_p = 4.5;            ///< ATC_ANG_RLL_P, ATC_ANG_PIT_P: attitude error to rate, 1/s
  double yaw_slew_dps = 60;        ///< ATC_SLEW_YAW: the heading's fastest turn, deg/s
  double yaw_accel_max_dss = 270;  ///< ATC_ACCEL_Y_MAX: the heading's angular acceleration, deg/s^2
  // AC_PosControl's gains (PSC_*).
  double pos_xy_p = 1.0;
  double vel_xy_p = 2.0, vel_xy_i = 1.0, vel_xy_d = 0.25;
  double vel_xy_imax = 10.0;  ///< m/s^2 (PSC_VELXY_IMAX 1000 cm/s^2)
  double vel_xy_filter_hz = 5.0, vel_xy_d_filter_hz = 5.0;
  double pos_z_p = 1.0, vel_z_p = 5.0;
  double accel_z_p = 0.5, accel_z_i = 1.0;  ///< PSC_ACCZ_P, PSC_ACCZ_I: throttle per 1000 cm/s^2 (and per s)
  double hover_throttle = 0.39;             ///< MOT_THST_HOVER: the throttle that hovers
  double land_speed_mps = 0.5;              ///< LAND_SPEED: the descent after the goal (NAV_LAND)
  /// How long after the goal counts reached the NAV_LAND descent begins
  /// (ArduCopter first flies a leg to the land point at its altitude; 1.3 s
  /// in SITL).
  double land_delay_s = 1.3;

  /// The jerk's rate of change ArduCopter derives from the jerk and the
  /// attitude's time constant (half what the airframe could follow).
  [[nodiscard]] double snap() const;
};

/// The airframe the controller flies: its mass and drag (ArduPilot SITL's
/// multicopter law, docs/autopilot-model.md): on each body axis i the
/// airspeed's component u_i meets 0.5 rho CdA u_i |u_i| (for flight along
/// the nose, level, the momentum model's 0.5 rho S_FP v^2), and the rotors'
/// momentum drag k sqrt(T / m g) u, linear in the airspeed and growing with
/// the root of the thrust T. Air flowing into the rotors along the thrust
/// axis at v_in takes 0.5 rho A_eff v_in^2 off the thrust.
struct Airframe {
  double mass_kg = 1.5;
  double drag_area_m2 = 0.043;       ///< CdA per body axis
  double rotor_drag_ns_per_m = 0.0;  ///< k: the rotors' momentum drag at hover thrust
  double inflow_area_m2 = 0.0;       ///< A_eff: all rotors' effective disc area (0: thrust ignores inflow)
  double air_density = 1.225;
  double tilt_lag_s = 0.03;   ///< how the attained roll and pitch rates follow the rate loop's target (first order)
  double tilt_delay_s = 0.0;  ///< and how late (a dead time)
  /// How late the autopilot's horizontal position estimate (its EKF's)
  /// trails the true position: the position loop and the time scaling see
  /// where the vehicle was this long ago (the velocity and height are
  /// current).
  double position_lag_s = 0.0;
  /// How high the autopilot sits above the ground when it arms: its home
  /// altitude, from which the file's relative altitudes are flown.
  double home_height_m = 0.0;
};

/// One instant of the flight.
struct FlownSample {
  double t = 0;  ///< seconds from leaving the start
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 accel = Vec3::Zero();
};

struct FlownTrajectory {
  std::vector<FlownSample> samples;      ///< from leaving the start to rest at the goal
  double duration_s = 0;                 ///< flight_time_s
  std::vector<double> waypoint_times_s;  ///< per mission point, start 0: closest approach
  std::vector<double> reached_s;         ///< when the autopilot counted each waypoint reached
  double max_tilt_deg = 0;               ///< the largest tilt the controller commanded
  bool tilt_saturated = false;           ///< the tilt limit capped the controller somewhere
  bool completed = true;                 ///< false: the flight did not come to rest within the time limit
};

struct FlyOptions {
  double control_rate_hz = 400;  ///< ArduCopter's main loop
  int sample_every = 4;          ///< store every n-th control step
  double max_time_s = 7200;      ///< give up (completed = false) after this, or when the vehicle stops getting on
  double rest_speed_mps = 0.1;   ///< at rest below this speed, as the SITL corpus measures it
  /// > 0: the wind weakens below this height above home as sqrt(h / it)
  /// (ArduPilot SITL's SIM_WIND_T 0 profile, SIM_WIND_T_ALT); 0: uniform.
  double wind_sqrt_below_m = 0;
  bool waypoint_times = true;                 ///< time each waypoint's closest approach (flies on 3 s past the goal)
  std::vector<Vec3>* target_track = nullptr;  ///< diagnostics: the navigation target at each stored sample
  /// Diagnostics: the navigation target (position, velocity, acceleration) at
  /// each stored sample, timed as the trajectory's samples.
  std::vector<FlownSample>* targets = nullptr;
};

/// Flies `mission` with `params` and `airframe` in `wind` (the air's ENU
/// velocity). Positions are in the autopilot's own frame.
FlownTrajectory fly(const WaypointMission& mission, const ArduCopterParams& params, const Airframe& airframe,
                    const Vec3& wind, const FlyOptions& options = {});

}  // namespace uavplan::autopilot
