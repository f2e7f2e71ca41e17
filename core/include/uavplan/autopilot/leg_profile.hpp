#pragma once
// The speed profile ArduCopter 4.x flies along one straight leg of a
// waypoint mission: jerk-limited, with the jerk itself ramped as a raised
// cosine (docs/autopilot-model.md, section 2). The motion is 1-D: distance
// along the leg against time, from rest to rest, with a block of phases
// that accelerates, a block that changes speed (DO_CHANGE_SPEED mid-leg), a
// cruise and a block that decelerates.
#include <array>
#include <cstddef>

namespace uavplan::autopilot {

/// The largest value along a direction with horizontal part `horizontal`
/// and vertical part `vertical` (any length) whose horizontal component is
/// at most `xy_max` and whose vertical one at most `up_max` (climbing) or
/// `down_max` (descending): how ArduCopter turns its horizontal, climb and
/// descent limits into one limit along a sloped leg.
double directional_limit(double horizontal, double vertical, double xy_max, double up_max, double down_max);

/// Kinematic limits along one leg.
struct LegLimits {
  double snap = 0;   ///< m/s^4: how fast the jerk ramps
  double jerk = 0;   ///< m/s^3
  double accel = 0;  ///< m/s^2 along the leg
  double speed = 0;  ///< m/s along the leg
};

/// Distance, speed and acceleration along the leg at one instant.
struct LegState {
  double accel = 0;
  double speed = 0;
  double distance = 0;
};

class LegProfile {
 public:
  /// An empty leg (zero length): it is over before it starts.
  LegProfile() = default;
  /// From rest to rest over `length` metres. Non-positive limits or length
  /// leave the leg empty.
  LegProfile(double length, const LegLimits& limits);

  [[nodiscard]] bool empty() const { return !built_; }
  [[nodiscard]] double length() const { return length_; }
  [[nodiscard]] const LegLimits& limits() const { return limits_; }

  /// The state at time t (seconds from the leg's start).
  [[nodiscard]] LegState at(double t) const;

  // Inline: the navigator asks them several times a control step.
  /// When it comes to rest at the end.
  [[nodiscard]] double duration() const { return built_ ? phases_[kDecelEnd].end_time : 0.0; }
  /// When the acceleration block ends.
  [[nodiscard]] double accel_end() const { return built_ ? phases_[kAccelEnd].end_time : 0.0; }
  /// When the deceleration block starts.
  [[nodiscard]] double decel_start() const { return built_ ? phases_[kCruise].end_time : 0.0; }
  [[nodiscard]] double cruise_end() const { return decel_start(); }
  /// The fastest the leg flies (0 for an empty one).
  [[nodiscard]] double peak_speed() const;

  /// A new speed limit from time `now` on (DO_CHANGE_SPEED): the rest of
  /// the leg is re-planned as ArduCopter re-plans it, keeping what has been
  /// flown. No effect once the leg decelerates to its end.
  void change_speed(double speed, double now);

 private:
  // What each phase does to the jerk.
  enum class Shape : unsigned char { polynomial, rise, fall };
  struct Phase {
    Shape shape = Shape::polynomial;
    double jerk = 0;  ///< constant jerk (polynomial), or the peak reached or left (rise, fall)
    double end_time = 0;
    LegState end;
  };
  // The fixed layout: 0 the start, 1-7 acceleration, 8-14 speed change,
  // 15 cruise, 16-22 deceleration.
  static constexpr std::size_t kPhases = 23, kAccelHold = 4, kAccelEnd = 7, kChangeEnd = 14, kCruise = 15,
                               kDecelEnd = 22;

  // Times of one speed-change block from `v0` to `v1` within `distance`.
  struct Block {
    double jerk = 0, ramp = 0, hold_up = 0, hold_accel = 0, hold_down = 0;
  };
  [[nodiscard]] Block solve_block(double v0, double v1, double distance) const;

  void append(std::size_t& i, Shape shape, double duration, double jerk);
  void append_pulse(std::size_t& i, double ramp, double jerk, double hold);
  void append_block(std::size_t& i, const Block& b, bool decelerate);
  void append_reversed_block(std::size_t& i, const Block& b);
  void fill_from(std::size_t first, std::size_t last, std::size_t source);
  void build_from_rest();
  void extend_cruise_to(double distance);
  [[nodiscard]] LegState evaluate(std::size_t phase, double t) const;

  std::array<Phase, kPhases> phases_{};
  mutable std::size_t hint_ = 0;  ///< the phase the last at() found: time mostly moves on
  LegLimits limits_;
  double length_ = 0;
  bool built_ = false;
};

}  // namespace uavplan::autopilot
