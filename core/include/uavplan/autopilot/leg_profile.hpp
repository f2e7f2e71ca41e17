#pragma once
// The speed profile ArduCopter 4.x flies along one straight leg of a
// waypoint mission: jerk-limited, with the jerk itself ramped as a raised
// cosine (docs/autopilot-model.md, section 2). The motion is 1-D: distance
// along the leg against time, from rest to rest, with a block of phases
// that accelerates, a block that changes speed (DO_CHANGE_SPEED mid-leg), a
// cruise and a block that decelerates.
#include <algorithm>
#include <array>
#include <cstddef>
#include <numbers>

namespace uavplan::autopilot {

namespace detail {

// sin and cos of w in [0, pi] (a ramp's phase), as Taylor series about pi/2
// to the 15th order: within 1e-11 of libm's and several times faster; the
// profile evaluates them for every leg at every control step. With
// x = w - pi/2 (|x| <= pi/2): sin(w) = cos(x), cos(w) = -sin(x).
inline double series_sin(double x, double x2) {
  return x * (1 + x2 * (-1.0 / 6 +
                        x2 * (1.0 / 120 +
                              x2 * (-1.0 / 5040 + x2 * (1.0 / 362880 + x2 * (-1.0 / 39916800 +
                                                                             x2 * (1.0 / 6227020800.0 +
                                                                                   x2 * (-1.0 / 1307674368000.0))))))));
}

inline double series_cos(double x2) {
  return 1 + x2 * (-1.0 / 2 +
                   x2 * (1.0 / 24 +
                         x2 * (-1.0 / 720 +
                               x2 * (1.0 / 40320 +
                                     x2 * (-1.0 / 3628800 + x2 * (1.0 / 479001600 + x2 * (-1.0 / 87178291200.0)))))));
}

// cos(w) alone (the speed needs no sine).
inline double cos_0_pi(double w) {
  const double x = w - std::numbers::pi / 2;
  return -series_sin(x, x * x);
}

}  // namespace detail

/// A leg's direction as the parts of a unit vector: horizontal (>= 0) and
/// vertical; not valid for a leg of no length.
struct LegSlope {
  double horizontal = 0;
  double vertical = 0;
  bool valid = false;
};
[[nodiscard]] LegSlope leg_slope(double horizontal, double vertical);

/// The largest value along a direction with horizontal part `horizontal`
/// and vertical part `vertical` (any length) whose horizontal component is
/// at most `xy_max` and whose vertical one at most `up_max` (climbing) or
/// `down_max` (descending): how ArduCopter turns its horizontal, climb and
/// descent limits into one limit along a sloped leg.
double directional_limit(double horizontal, double vertical, double xy_max, double up_max, double down_max);
/// The same for a slope leg_slope() made (a leg's speed and acceleration
/// limits share it).
double directional_limit(const LegSlope& slope, double xy_max, double up_max, double down_max);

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
  /// The same, in place (the planner's inner loop rebuilds its legs).
  void reset(double length, const LegLimits& limits);

  [[nodiscard]] bool empty() const { return !built_; }
  [[nodiscard]] double length() const { return length_; }
  [[nodiscard]] const LegLimits& limits() const { return limits_; }

  /// The state at time t (seconds from the leg's start).
  [[nodiscard]] LegState at(double t) const;
  /// at(t).speed alone, for less (the objective's energy quadrature, which
  /// asks it at every node: inline).
  [[nodiscard]] double speed_at(double t) const {
    if (!built_) return 0;
    const std::size_t i = phase_at(t);
    if (i == 0 || i == kPhases) {
      const Phase& p = phases_[i == 0 ? 0 : kPhases - 1];
      return p.end.speed + p.end.accel * (t - p.end_time);
    }
    const Phase& prev = phases_[i - 1];
    const Phase& p = phases_[i];
    const LegState s = prev.end;
    const double tau = t - prev.end_time, d = p.end_time - prev.end_time, j = p.jerk;
    if (p.shape == Shape::polynomial) return s.speed + s.accel * tau + 0.5 * j * tau * tau;
    if (!(d > 0)) return s.speed;
    const double k = d / std::numbers::pi, sign = p.shape == Shape::rise ? -1.0 : 1.0;
    const double cs = detail::cos_0_pi(tau / k);
    return s.speed + s.accel * tau + 0.5 * j * (0.5 * tau * tau - sign * k * k * (cs - 1));
  }
  /// at(t).distance alone (the objective's track corners).
  [[nodiscard]] double distance_at(double t) const {
    if (!built_) return 0;
    const std::size_t i = phase_at(t);
    if (i == 0 || i == kPhases) {
      const Phase& p = phases_[i == 0 ? 0 : kPhases - 1];
      const double tau = t - p.end_time;
      return std::max(0.0, p.end.distance + p.end.speed * tau + 0.5 * p.end.accel * tau * tau);
    }
    const Phase& prev = phases_[i - 1];
    const Phase& p = phases_[i];
    const LegState s = prev.end;
    const double tau = t - prev.end_time, d = p.end_time - prev.end_time, j = p.jerk;
    double distance = s.distance;
    if (p.shape == Shape::polynomial) {
      distance = s.distance + s.speed * tau + 0.5 * s.accel * tau * tau + j * tau * tau * tau / 6;
    } else if (d > 0) {
      const double k = d / std::numbers::pi, sign = p.shape == Shape::rise ? -1.0 : 1.0;
      const double x = tau / k - std::numbers::pi / 2, sn = detail::series_cos(x * x);
      distance = s.distance + s.speed * tau + 0.5 * s.accel * tau * tau +
                 0.5 * j * (tau * tau * tau / 6 + sign * k * k * tau - sign * k * k * k * sn);
    }
    return std::max(0.0, distance);
  }
  /// at(t).distance for t at or after duration(): where the leg ends.
  [[nodiscard]] double end_distance() const { return built_ ? std::max(0.0, phases_[kDecelEnd].end.distance) : 0.0; }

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
  /// The largest |jerk|, |acceleration| and |speed| anywhere on the leg:
  /// each is extreme at a phase's end (the jerk at a ramp's), so these
  /// bound how fast the state can change (TargetTimeline's blend search).
  [[nodiscard]] LegState peak_magnitudes(double& jerk) const;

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
  void mirror_accel_block();
  void build_from_rest();
  void extend_cruise_to(double distance);
  [[nodiscard]] LegState evaluate(std::size_t phase, double t) const;
  // The first phase not yet over at t: the one found last or the next
  // (time mostly moves on), else by bisection (the blend search's probes
  // and the track's corners jump both ways). The phases' end times never
  // decrease, so this is the one a scan from the start would find.
  [[nodiscard]] std::size_t phase_at(double t) const {
    const std::size_t h = hint_;
    if (h < kPhases && t < phases_[h].end_time) {
      if (h == 0 || !(t < phases_[h - 1].end_time)) return h;
    } else if (h + 1 < kPhases && t < phases_[h + 1].end_time) {
      if (!(t < phases_[h].end_time)) return hint_ = h + 1;
    }
    std::size_t first = 0, count = kPhases;
    while (count > 0) {
      const std::size_t half = count / 2;
      if (t < phases_[first + half].end_time) {
        count = half;
      } else {
        first += half + 1;
        count -= half + 1;
      }
    }
    return hint_ = first;
  }

  std::array<Phase, kPhases> phases_{};
  mutable std::size_t hint_ = 0;  ///< the phase the last at() found: time mostly moves on
  LegLimits limits_;
  double length_ = 0;
  bool built_ = false;
};

}  // namespace uavplan::autopilot
