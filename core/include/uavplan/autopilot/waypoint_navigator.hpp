#pragma once
// ArduCopter's waypoint navigation as a target generator (AC_WPNav's
// behaviour, docs/autopilot-model.md section 3): one jerk-limited profile
// per leg; at a "fast" waypoint the next leg starts while this one still
// decelerates, once the midpoint of the blend lies within WPNAV_RADIUS and
// is slow enough; the two profiles add up into the corner the vehicle flies.
#include <cstddef>
#include <optional>
#include <vector>

#include "uavplan/autopilot/leg_profile.hpp"
#include "uavplan/geometry/vec.hpp"

namespace uavplan::autopilot {

/// The navigation limits, SI units (the WPNAV_* parameters).
struct NavigationLimits {
  double speed_xy = 10;     ///< WPNAV_SPEED until a speed command
  double speed_up = 2.5;    ///< WPNAV_SPEED_UP
  double speed_down = 1.5;  ///< WPNAV_SPEED_DN
  double accel_xy = 2.5;    ///< WPNAV_ACCEL
  double accel_z = 1.0;     ///< WPNAV_ACCEL_Z
  double accel_corner = 5;  ///< WPNAV_ACCEL_C (resolved: 2 WPNAV_ACCEL where the parameter is 0)
  double jerk = 1.0;        ///< WPNAV_JERK
  double snap = 0;          ///< from the jerk and ATC_INPUT_TC (ArduCopterParams::snap)
  double wp_radius = 2.0;   ///< WPNAV_RADIUS
};

/// What a waypoint mission asks of the navigation: the vertices from the
/// start (where the vehicle hovers) to the goal, the horizontal speed
/// command in force from each leg on (DO_CHANGE_SPEED before the waypoint
/// the leg flies to; nullopt: unchanged) and the hold at each waypoint the
/// leg ends at (seconds; > 0 stops the vehicle there).
struct WaypointMission {
  std::vector<Vec3> points;
  std::vector<std::optional<double>> speed_commands;  ///< one per leg, may be shorter
  std::vector<double> holds_s;                        ///< one per leg, may be shorter
};

struct NavigationTarget {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 accel = Vec3::Zero();
};

class WaypointNavigator {
 public:
  WaypointNavigator(const WaypointMission& mission, const NavigationLimits& limits);

  /// Moves the target on by `dt` seconds of trajectory time (ArduCopter
  /// slows it when the vehicle lags). `vehicle`: where the vehicle is (a
  /// waypoint it stops at counts as reached only within WPNAV_RADIUS).
  /// `now`: the clock, for the reached times.
  NavigationTarget advance(double dt, const Vec3& vehicle, double now);

  [[nodiscard]] bool done() const { return done_; }
  /// When each waypoint (points[1..]) counted as reached, on the `now` clock.
  [[nodiscard]] const std::vector<double>& reached_s() const { return reached_; }

 private:
  struct Leg {
    LegProfile profile;
    Vec3 delta = Vec3::Zero();  ///< origin to destination
    Vec3 unit = Vec3::Zero();
    double elapsed = 0;
    double accel_z = 0;  ///< the vertical limit the blend respects
    void advance(double dt) { elapsed = std::min(elapsed + dt, profile.duration()); }
    [[nodiscard]] bool finished() const { return elapsed >= profile.duration(); }
    [[nodiscard]] double remaining() const { return profile.duration() - elapsed; }
    /// Position (from the origin), velocity and acceleration at time t.
    [[nodiscard]] NavigationTarget at(double t) const;
  };

  [[nodiscard]] Leg make_leg(std::size_t k) const;
  [[nodiscard]] bool is_fast(std::size_t k) const;
  [[nodiscard]] bool blend_may_start() const;
  void start_from_rest(std::size_t k);
  void pass_fast_waypoint();
  void change_speed(std::size_t k);

  WaypointMission mission_;
  NavigationLimits limits_;
  std::size_t k_ = 0;  ///< the leg flown: points[k] -> points[k+1]
  double speed_xy_;
  Vec3 origin_;
  Leg prev_, this_, next_;
  bool fast_ = false;
  bool done_ = false;
  double hold_left_ = -1;  ///< seconds still to hover at a waypoint; < 0 when not holding
  std::vector<double> reached_;
};

}  // namespace uavplan::autopilot
