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
  // Estrin's scheme: pairs of terms in x^2 combined by x^4 and x^8, so
  // the dependent chain is four multiply-adds long rather than eight (the
  // speed at a quadrature node waits on it).
  const double x4 = x2 * x2, x8 = x4 * x4;
  const double p01 = 1 + x2 * (-1.0 / 6), p23 = 1.0 / 120 + x2 * (-1.0 / 5040);
  const double p45 = 1.0 / 362880 + x2 * (-1.0 / 39916800), p67 = 1.0 / 6227020800.0 + x2 * (-1.0 / 1307674368000.0);
  return x * ((p01 + x4 * p23) + x8 * (p45 + x4 * p67));
}

inline double series_cos(double x2) {
  const double x4 = x2 * x2, x8 = x4 * x4;
  const double p01 = 1 + x2 * (-1.0 / 2), p23 = 1.0 / 24 + x2 * (-1.0 / 720);
  const double p45 = 1.0 / 40320 + x2 * (-1.0 / 3628800), p67 = 1.0 / 479001600 + x2 * (-1.0 / 87178291200.0);
  return (p01 + x4 * p23) + x8 * (p45 + x4 * p67);
}

// A ramp's phase runs at pi / duration: each ramp keeps that rate, so that
// reading it multiplies (a division's latency is the inner loop's).
inline constexpr double kInvPi = 1 / std::numbers::pi;
inline constexpr double kSixth = 1.0 / 6;  // x / 6 is a division; x * kSixth is not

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
  double per_horizontal = 0;  ///< 1 / horizontal (0 for a vertical leg): limits multiply by it
  double per_vertical = 0;    ///< 1 / |vertical| (0 for a level leg)
};
[[nodiscard]] LegSlope leg_slope(double horizontal, double vertical);
/// The same for a leg whose length (the hypotenuse) is known already.
[[nodiscard]] LegSlope leg_slope(double horizontal, double vertical, double length);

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
    if (mirrored_) {
      bool back = false;
      const double x = into_acceleration(t, back);
      if (!(x > 0)) return 0;  // at rest before the start and after the end
      const std::size_t i = accel_phase_at(x);
      return i > kAccelEnd ? phases_[kAccelEnd].end.speed : speed_in(i, x);
    }
    const std::size_t i = phase_at(t);
    if (i == 0 || i == kPhases) {
      const Phase& p = phases_[i == 0 ? 0 : kPhases - 1];
      return p.end.speed + p.end.accel * (t - p.end_time);
    }
    return speed_in(i, t);
  }
  /// at(t).distance alone (the objective's track corners).
  [[nodiscard]] double distance_at(double t) const {
    if (!built_) return 0;
    if (mirrored_) {
      bool back = false;
      const double x = into_acceleration(t, back);
      if (!(x > 0)) return back ? end_distance() : 0.0;
      const std::size_t i = accel_phase_at(x);
      if (i > kAccelEnd) return cruise_distance_at(t);
      const double d = distance_in(i, x);
      return std::max(0.0, back ? phases_[kDecelEnd].end.distance - d : d);
    }
    const std::size_t i = phase_at(t);
    if (i == 0 || i == kPhases) {
      const Phase& p = phases_[i == 0 ? 0 : kPhases - 1];
      const double tau = t - p.end_time;
      return std::max(0.0, p.end.distance + p.end.speed * tau + 0.5 * p.end.accel * tau * tau);
    }
    return std::max(0.0, distance_in(i, t));
  }
  /// at(t) for t in [0, accel_end()], searching the acceleration's phases
  /// alone (a blend lies within the next leg's acceleration).
  [[nodiscard]] LegState accelerating_at(double t) const;
  /// at(t).distance for the same t.
  [[nodiscard]] double accelerating_distance_at(double t) const;
  /// at(duration() - t) for t in [0, accel_end()]. A leg flown from rest
  /// to rest decelerates as it accelerated, run backwards (mirror_accel_block),
  /// so this is accelerating_at(t) mirrored (equal but for rounding): the
  /// acceleration turned, the distance counted back from the end.
  [[nodiscard]] LegState decelerating_at(double t) const;
  /// decelerating_at(t).distance alone (the objective's track corners).
  [[nodiscard]] double decelerating_distance_at(double t) const {
    if (!mirrored_) return at(duration() - t).distance;
    return std::max(0.0, end_distance() - accelerating_distance_at(t));
  }
  /// The speed half way between accel_end() and decel_start(): the
  /// cruise's, for a leg flown from rest to rest (0 for an empty leg).
  [[nodiscard]] double cruise_speed() const {
    if (!built_) return 0;
    return mirrored_ ? phases_[kAccelEnd].end.speed : speed_at(0.5 * (accel_end() + decel_start()));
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
    double per_k = 0;  ///< a ramp's pi / duration (0 for a polynomial phase)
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

  // `per_ramp` is pi / duration for a ramp (a block's four ramps share one
  // duration: one division), unused for a polynomial phase.
  void append(std::size_t& i, Shape shape, double duration, double jerk, double per_ramp = 0);
  void append_pulse(std::size_t& i, double ramp, double per_ramp, double jerk, double hold);
  void append_block(std::size_t& i, const Block& b, bool decelerate);
  void fill_from(std::size_t first, std::size_t last, std::size_t source);
  void mirror_accel_block();
  void complete_mirror();
  void build_from_rest();
  void extend_cruise_to(double distance);
  [[nodiscard]] LegState evaluate(std::size_t phase, double t) const;
  // evaluate(i, t).speed and .distance alone, for a phase 1 to kPhases - 1.
  [[nodiscard]] double speed_in(std::size_t i, double t) const {
    const Phase& prev = phases_[i - 1];
    const Phase& p = phases_[i];
    const LegState s = prev.end;
    const double tau = t - prev.end_time, d = p.end_time - prev.end_time, j = p.jerk;
    if (p.shape == Shape::polynomial) return s.speed + s.accel * tau + 0.5 * j * tau * tau;
    if (!(d > 0)) return s.speed;
    const double k = d * detail::kInvPi, sign = p.shape == Shape::rise ? -1.0 : 1.0;
    const double cs = detail::cos_0_pi(tau * p.per_k);
    return s.speed + s.accel * tau + 0.5 * j * (0.5 * tau * tau - sign * k * k * (cs - 1));
  }
  [[nodiscard]] double distance_in(std::size_t i, double t) const {
    const Phase& prev = phases_[i - 1];
    const Phase& p = phases_[i];
    const LegState s = prev.end;
    const double tau = t - prev.end_time, d = p.end_time - prev.end_time, j = p.jerk;
    if (p.shape == Shape::polynomial)
      return s.distance + s.speed * tau + 0.5 * s.accel * tau * tau + j * tau * tau * tau * detail::kSixth;
    if (!(d > 0)) return s.distance;
    const double k = d * detail::kInvPi, sign = p.shape == Shape::rise ? -1.0 : 1.0;
    const double x = tau * p.per_k - std::numbers::pi / 2, sn = detail::series_cos(x * x);
    return s.distance + s.speed * tau + 0.5 * s.accel * tau * tau +
           0.5 * j * (tau * tau * tau * detail::kSixth + sign * k * k * tau - sign * k * k * k * sn);
  }
  // A mirrored leg read from its acceleration: t itself, or in the
  // deceleration (`back`) the time left to the end.
  [[nodiscard]] double into_acceleration(double t, bool& back) const {
    back = t > phases_[kCruise].end_time;
    return back ? phases_[kDecelEnd].end_time - t : t;
  }
  // In the cruise, phase kCruise (its jerk and acceleration are 0).
  [[nodiscard]] double cruise_distance_at(double t) const {
    const Phase& top = phases_[kAccelEnd];  // what the empty speed change (8-14) holds
    return std::max(0.0, top.end.distance + top.end.speed * (t - top.end_time));
  }
  // The first acceleration phase (1 to kAccelEnd) not over at t, or
  // kAccelEnd + 1 at or after the acceleration's end: first_not_over(1,
  // kAccelEnd, t), walked to from the phase found last. The energy
  // quadrature reads a leg's ramps in order, up from its start and back
  // from its end, so the walk mostly stays or moves one phase, where a
  // bisection takes three data-dependent branches.
  [[nodiscard]] std::size_t accel_phase_at(double t) const {
    std::size_t i = accel_hint_;
    while (i <= kAccelEnd && !(t < phases_[i].end_time)) ++i;
    while (i > 1 && t < phases_[i - 1].end_time) --i;
    return accel_hint_ = i;
  }
  // The first of `count` phases from `first` whose end is after t (their
  // end times never decrease), or first + count: a bisection.
  [[nodiscard]] std::size_t first_not_over(std::size_t first, std::size_t count, double t) const {
    while (count > 0) {
      const std::size_t half = count / 2;
      if (t < phases_[first + half].end_time) {
        count = half;
      } else {
        first += half + 1;
        count -= half + 1;
      }
    }
    return first;
  }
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
    return hint_ = first_not_over(0, kPhases, t);
  }

  std::array<Phase, kPhases> phases_{};
  mutable std::size_t hint_ = 0;        ///< the phase the last at() found: time mostly moves on
  mutable std::size_t accel_hint_ = 1;  ///< the same for accel_phase_at(), 1 to kAccelEnd + 1
  LegLimits limits_;
  double length_ = 0;
  bool built_ = false;
  bool mirrored_ = false;  ///< built from rest: the deceleration is the acceleration reversed
  bool complete_ = true;   ///< every phase written (a mirrored leg writes 8-14 and 16-21 on demand)
};

}  // namespace uavplan::autopilot
