#include "uavplan/autopilot/leg_profile.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace uavplan::autopilot {

namespace {

constexpr double kPi = std::numbers::pi;
// ArduPilot works in single precision and treats |x| < FLT_EPSILON as zero;
// a leg's direction within that of vertical is flown as vertical.
constexpr double kZero = 1.1920929e-07;

void sin_cos_0_pi(double w, double& sn, double& cs) {
  const double x = w - kPi / 2, x2 = x * x;
  sn = detail::series_cos(x2);
  cs = -detail::series_sin(x, x2);
}

bool valid_times(double jerk, double ramp, double up, double accel, double down) {
  for (double x : {jerk, ramp, up, accel, down})
    if (!std::isfinite(x) || x < 0) return false;
  return true;
}

// The distance two full pulses to acceleration `a` and back cover, no hold
// at it: the left side of accel_for_distance()'s equation.
// (`per_jerk` is 1 / jerk: the profile's build multiplies rather than divides.)
double pulses_distance(double per_jerk, double ramp, double v0, double a) {
  return ((a * per_jerk * per_jerk + 2 * ramp * per_jerk) * a + ramp * ramp + 2 * v0 * per_jerk) * a + 2 * v0 * ramp;
}

// A bound on cbrt(q) from above, within 0.1 %: an estimate from the
// exponent's bits (a few per cent off), then one Newton step, which lands
// above the root from any positive start (the mean of y, y and q / y^2 is
// at least their geometric mean, cbrt(q)); rounding may leave it an ulp
// below. accel_for_distance() needs only a start above its root, and
// std::cbrt cost more than the rest of its search.
double cube_root_above(double q) {
  if (!(q > 1e-300 && q < 1e300)) return std::cbrt(q);
  const double y = std::bit_cast<double>(std::bit_cast<std::uint64_t>(q) / 3 + 0x2A9F7893782DA1CEull);
  return (2 * y + q / (y * y)) * (1.0 / 3);
}

// The acceleration that reaches `distance` with full pulses and no hold at
// it: the root A > 0 of A^3/J^2 + 2 t A^2/J + (t^2 + 2 v0/J) A + 2 v0 t = d.
// (`jerk` and `per_ramp` give 1 / c3 and 1 / c2 without a division.)
double accel_for_distance(double jerk, double per_jerk, double ramp, double per_ramp, double v0, double distance) {
  // f is increasing and convex on A > 0, so Newton from above falls to the root.
  const double c3 = per_jerk * per_jerk, c2 = 2 * ramp * per_jerk, c1 = ramp * ramp + 2 * v0 * per_jerk,
               c0 = 2 * v0 * ramp - distance;
  if (c0 >= 0) return 0;
  // Each term alone reaching -c0 bounds the root from above (each within
  // rounding: Newton from a start an ulp below stops there, as close).
  const double by_linear = v0 == 0 ? -c0 * per_ramp * per_ramp : -c0 / c1;
  double a = std::min({cube_root_above(-c0 * jerk * jerk), std::sqrt(-c0 * 0.5 * jerk * per_ramp), by_linear});
  // Newton converges quadratically: after a step of relative size s the
  // error is about s^2, so once a step is under 1e-7 the root is there to
  // rounding and no further step (a division, on the build's critical
  // path) need confirm it.
  for (int i = 0; i < 50; ++i) {
    const double f = ((c3 * a + c2) * a + c1) * a + c0;
    const double step = f / ((3 * c3 * a + 2 * c2) * a + c1);
    if (!(step > 1e-14 * a)) break;
    a -= step;
    if (step < 1e-7 * a) break;
  }
  return a;
}

}  // namespace

LegSlope leg_slope(double horizontal, double vertical) {
  // Leg lengths are far from overflow: no need for hypot's care (and cost).
  return leg_slope(horizontal, vertical, std::sqrt(horizontal * horizontal + vertical * vertical));
}

LegSlope leg_slope(double horizontal, double vertical, double length) {
  if (!(length > 0)) return {};
  const double per_length = 1 / length;
  LegSlope out{std::abs(horizontal) * per_length, vertical * per_length, true};
  if (out.horizontal > 0) out.per_horizontal = 1 / out.horizontal;
  if (out.vertical != 0) out.per_vertical = 1 / std::abs(out.vertical);
  return out;
}

double directional_limit(const LegSlope& d, double xy_max, double up_max, double down_max) {
  if (!(xy_max > 0) || !(up_max > 0) || !(down_max > 0) || !d.valid) return 0;
  const double h = d.horizontal, v = d.vertical;
  if (h < kZero) return v > 0 ? up_max : down_max;
  if (std::abs(v) < kZero) return xy_max * d.per_horizontal;
  // The slope |v| / h against the vertical limit's over the horizontal's,
  // both sides times h * xy_max (> 0).
  const double vertical_max = v > 0 ? up_max : down_max;
  return std::abs(v) * xy_max < vertical_max * h ? xy_max * d.per_horizontal : vertical_max * d.per_vertical;
}

double directional_limit(double horizontal, double vertical, double xy_max, double up_max, double down_max) {
  return directional_limit(leg_slope(horizontal, vertical), xy_max, up_max, down_max);
}

LegProfile::LegProfile(double length, const LegLimits& limits) { reset(length, limits); }

void LegProfile::reset(double length, const LegLimits& limits) {
  limits_ = limits;
  length_ = length;
  hint_ = 0;
  accel_hint_ = 1;
  built_ = false;
  mirrored_ = false;
  complete_ = true;
  if (!(length > 0) || !(limits.snap > 0) || !(limits.jerk > 0) || !(limits.accel > 0) || !(limits.speed > 0)) {
    length_ = 0;
    return;
  }
  build_from_rest();
}

// How ArduCopter times one change of speed (an acceleration block): a jerk
// pulse up, a hold at the acceleration reached, a pulse down, each pulse a
// raised-cosine ramp of the jerk, a hold at it, and a ramp back. Which
// limit binds decides the shape (doc section 2.2).
LegProfile::Block LegProfile::solve_block(double v0, double v1, double distance) const {
  Block none;
  const double snap = limits_.snap;
  double jerk = limits_.jerk, accel = limits_.accel;
  if (!(snap > 0) || !(jerk > 0) || !(accel > 0) || !(v1 > 0) || !(distance > 0) || v0 >= v1) return none;
  double ramp = jerk * kPi / (2 * snap);
  const double per_ramp = 1 / ramp;
  const double reach =
      std::min({accel, 0.5 * (v1 - v0) * per_ramp, 0.25 * (distance - 4 * v0 * ramp) * per_ramp * per_ramp});
  if (!(reach > 0)) return none;

  // The hold at the acceleration that the speed or the distance still allows.
  // (`a_per_j` is a / j: a multiplication at the jerk limit.)
  auto accel_hold = [&](double a, double a_per_j) {
    const double per_a = 1 / a;
    const double by_speed = (v1 - v0) * per_a - ramp - a_per_j;
    const double p = ramp + a_per_j;  // one pulse's length in time, less a ramp
    const double b = v0 + 1.5 * a * p;
    const double disc = b * b - 2 * a * (2 * v0 * p + a * p * p - distance);
    const double by_distance = (-b + std::sqrt(std::max(0.0, disc))) * per_a;
    return std::max(0.0, std::min(by_speed, by_distance));
  };

  Block out;
  if (reach < jerk * ramp) {
    // The jerk never reaches its limit: short ramps only.
    if (v0 == 0) {
      ramp = std::min({ramp, std::pow(distance * kPi / (8 * snap), 0.25), std::cbrt(v1 * kPi / (4 * snap)),
                       std::sqrt(accel * kPi / (2 * snap))});
      jerk = 2 * snap * ramp / kPi;
      accel = jerk * ramp;
    } else {
      accel = reach;
      jerk = accel / ramp;
    }
    if (!(v1 <= v0 + 2 * accel * ramp || distance <= 4 * v0 * ramp + 4 * accel * ramp * ramp))
      out.hold_accel = accel_hold(accel, accel / jerk);
  } else {
    const double per_jerk = 1 / jerk;
    const bool no_hold =
        v1 < v0 + accel * ramp + accel * accel * per_jerk ||
        distance < (accel * accel * accel + accel * jerk * (2 * v0 + 2 * accel * ramp)) * per_jerk * per_jerk +
                       2 * v0 * ramp + accel * ramp * ramp;
    if (no_hold) {
      const double by_speed = 0.5 * jerk * (-ramp + std::sqrt(ramp * ramp + 4 * (v1 - v0) * per_jerk));
      accel = std::min(accel, by_speed);
      // The distance binds only if the pulses at `accel` overrun it (the
      // root's equation is increasing): most legs skip the Newton search.
      if (pulses_distance(per_jerk, ramp, v0, accel) > distance)
        accel = std::min(accel, accel_for_distance(jerk, per_jerk, ramp, per_ramp, v0, distance));
    }
    out.hold_up = out.hold_down = accel * per_jerk - ramp;
    if (!no_hold) out.hold_accel = accel_hold(accel, accel * per_jerk);
  }
  out.jerk = jerk;
  out.ramp = ramp;
  if (!valid_times(out.jerk, out.ramp, out.hold_up, out.hold_accel, out.hold_down)) return none;
  return out;
}

void LegProfile::append(std::size_t& i, Shape shape, double duration, double jerk, double per_ramp) {
  const Phase& prev = phases_[i - 1];
  Phase& p = phases_[i++];
  const LegState s = prev.end;
  p.shape = shape;
  p.jerk = jerk;
  p.per_k = 0;
  if (!(duration > 0)) {
    p.shape = Shape::polynomial;
    p.jerk = shape == Shape::polynomial ? jerk : 0.0;
    p.end_time = prev.end_time;
    p.end = s;
    return;
  }
  const double t = duration;
  p.end_time = prev.end_time + t;
  switch (shape) {
    case Shape::polynomial:
      p.end = {s.accel + jerk * t, s.speed + s.accel * t + 0.5 * jerk * t * t,
               s.distance + s.speed * t + 0.5 * s.accel * t * t + jerk * t * t * t * detail::kSixth};
      break;
    case Shape::rise:
    case Shape::fall: {
      // At the ramp's end sin(pi) = 0 and cos(pi) = -1 (see evaluate()).
      const double sign = shape == Shape::rise ? -1.0 : 1.0, k = t * detail::kInvPi, k2 = k * k;
      p.per_k = per_ramp;
      p.end = {
          s.accel + 0.5 * jerk * t, s.speed + s.accel * t + 0.5 * jerk * (0.5 * t * t + sign * 2 * k2),
          s.distance + s.speed * t + 0.5 * s.accel * t * t + 0.5 * jerk * (t * t * t * detail::kSixth + sign * k2 * t)};
      break;
    }
  }
}

void LegProfile::append_pulse(std::size_t& i, double ramp, double per_ramp, double jerk, double hold) {
  append(i, Shape::rise, ramp, jerk, per_ramp);
  append(i, Shape::polynomial, hold, jerk);
  append(i, Shape::fall, ramp, jerk, per_ramp);
}

void LegProfile::append_block(std::size_t& i, const Block& b, bool decelerate) {
  const double j = decelerate ? -b.jerk : b.jerk;
  const double per_ramp = b.ramp > 0 ? kPi / b.ramp : 0.0;
  append_pulse(i, b.ramp, per_ramp, j, decelerate ? b.hold_down : b.hold_up);
  append(i, Shape::polynomial, b.hold_accel, 0);
  append_pulse(i, b.ramp, per_ramp, -j, decelerate ? b.hold_up : b.hold_down);
}

void LegProfile::fill_from(std::size_t first, std::size_t last, std::size_t source) {
  const Phase s = phases_[source];
  for (std::size_t i = first; i <= last; ++i)
    phases_[i] = {Shape::polynomial, 0, s.end_time, {0, s.end.speed, s.end.distance}};
}

// From rest to rest the deceleration is the acceleration run backwards
// (the same block, solve_block(0, speed, length / 2)): phase 16 + m is
// phase 7 - m reversed, a ramp's rise a fall; it ends where phase 6 - m
// ends, with the acceleration's sign turned, its distance the cruise's end
// plus what the acceleration covers after it. Equal to appending the block
// but for rounding, for a third of the cost.
void LegProfile::mirror_accel_block() {
  const Phase& cruise = phases_[kCruise];
  const Phase& top = phases_[kAccelEnd];
  for (std::size_t m = 0; m < kAccelEnd; ++m) {
    const Phase& src = phases_[kAccelEnd - m];
    const Phase& before = phases_[kAccelEnd - 1 - m];
    Phase& dst = phases_[kCruise + 1 + m];
    dst.shape = src.shape == Shape::rise ? Shape::fall : src.shape == Shape::fall ? Shape::rise : Shape::polynomial;
    dst.jerk = src.jerk;
    dst.per_k = src.per_k;  // the same duration
    dst.end_time = cruise.end_time + (top.end_time - before.end_time);
    dst.end = {-before.end.accel, before.end.speed, cruise.end.distance + (top.end.distance - before.end.distance)};
  }
}

// Only the acceleration, the cruise and the end are written: a mirrored
// leg is read through its acceleration (speed_at(), at(), ...), and
// complete_mirror() writes the phases between when a change of speed
// needs them (the planner's inner loop builds legs far more often).
void LegProfile::build_from_rest() {
  phases_[0] = {};
  const Block b = solve_block(0, limits_.speed, length_ / 2);
  std::size_t i = 1;
  append_block(i, b, false);
  Phase& top = phases_[kAccelEnd];
  top.end.accel = 0;
  // The cruise, as appending it after the empty speed change would.
  const double cruise = top.end.speed > 0 ? std::max(0.0, (length_ - 2 * top.end.distance) / top.end.speed) : 0.0;
  phases_[kCruise] = {Shape::polynomial, 0, top.end_time + cruise, {0, top.end.speed, top.end.distance}};
  if (cruise > 0) phases_[kCruise].end.distance += top.end.speed * cruise;
  // The end, where mirror_accel_block() puts it.
  const Phase& first = phases_[1];
  Phase& end = phases_[kDecelEnd];
  end.shape = first.shape == Shape::rise ? Shape::fall : first.shape == Shape::fall ? Shape::rise : Shape::polynomial;
  end.jerk = first.jerk;
  end.per_k = first.per_k;
  end.end_time = phases_[kCruise].end_time + top.end_time;
  end.end = {0, 0, phases_[kCruise].end.distance + top.end.distance};
  built_ = true;
  mirrored_ = true;
  complete_ = false;
}

void LegProfile::complete_mirror() {
  if (!built_ || complete_) return;
  complete_ = true;
  if (!mirrored_) return;
  fill_from(kAccelEnd + 1, kChangeEnd, kAccelEnd);  // no change of speed: what appending empty phases makes
  mirror_accel_block();
  phases_[kDecelEnd].end.accel = 0;
  phases_[kDecelEnd].end.speed = 0;
}

void LegProfile::extend_cruise_to(double distance) {
  const double gap = std::max(0.0, distance - phases_[kDecelEnd].end.distance);
  const double speed = phases_[kCruise].end.speed;
  const double dt = speed > 0 ? gap / speed : 0.0;
  for (std::size_t i = kCruise; i <= kDecelEnd; ++i) {
    phases_[i].end_time += dt;
    phases_[i].end.distance += gap;
  }
}

void LegProfile::change_speed(double speed, double now) {
  if (!built_ || !(speed > 0) || std::abs(speed - limits_.speed) <= kZero * std::max(1.0, speed)) return;
  limits_.speed = speed;
  if (now >= phases_[kCruise].end_time) return;  // already braking for the end
  complete_mirror();                             // what follows reads and rewrites every phase
  mirrored_ = false;                             // build_from_rest() below sets it again
  const double end_distance = phases_[kDecelEnd].end.distance;
  double end_speed = std::min(speed, phases_[kDecelEnd].end.speed);
  if (now <= 0) {
    build_from_rest();
    return;
  }
  // Keep what has been flown: the phases under way become the new start.
  if (now >= phases_[kAccelEnd].end_time && now <= phases_[kChangeEnd].end_time) {
    phases_[0] = {Shape::polynomial, 0, phases_[kAccelEnd].end_time, phases_[kAccelEnd].end};
    for (std::size_t i = 1; i <= kAccelEnd; ++i) phases_[i] = phases_[i + kAccelEnd];
    fill_from(kAccelEnd + 1, kChangeEnd, kAccelEnd);
  } else if (now > phases_[kChangeEnd].end_time) {
    const LegState here = at(now);
    phases_[0] = {Shape::polynomial,
                  0,
                  phases_[kChangeEnd].end_time,
                  {0, phases_[kChangeEnd].end.speed, phases_[kChangeEnd].end.distance}};
    for (std::size_t i = 1; i <= kChangeEnd; ++i)
      phases_[i] = {Shape::polynomial, 0, now, {0, here.speed, here.distance}};
  }
  // Still in the first acceleration, before its hold ends: aim lower.
  const Phase& hold = phases_[kAccelHold];
  if (now <= hold.end_time && hold.end_time - phases_[kAccelHold - 1].end_time > 0 &&
      speed < phases_[kAccelEnd].end.speed && hold.end.accel > 0) {
    const double lowest = phases_[kAccelEnd].end.speed -
                          hold.end.accel * (hold.end_time - std::max(now, phases_[kAccelHold - 1].end_time));
    const double target = std::max(lowest, speed);
    std::size_t i = 1;
    append_block(i, solve_block(phases_[0].end.speed, target, end_distance / 2), false);
    phases_[kAccelEnd].end.accel = 0;
    fill_from(kAccelEnd + 1, kCruise, kAccelEnd);
    i = kCruise + 1;
    append_block(i, solve_block(0, target, end_distance / 2), true);
    phases_[kDecelEnd].end.accel = 0;
    phases_[kDecelEnd].end.speed = std::max(0.0, phases_[kDecelEnd].end.speed);
    extend_cruise_to(end_distance);
  }
  // The speed-change block, from the speed the acceleration ends at.
  fill_from(kAccelEnd + 1, kChangeEnd, kAccelEnd);
  const double reached = phases_[kAccelEnd].end.speed;
  if (std::abs(speed - reached) > kZero * std::max(1.0, speed)) {
    const double room = phases_[kCruise].end.distance - phases_[kAccelEnd].end.distance;
    const double ramp_time = std::min(std::cbrt(std::abs(speed - reached) * kPi / (4 * limits_.snap)),
                                      limits_.jerk * kPi / (2 * limits_.snap));
    Block b;
    bool slower = false;
    if (speed < reached && ramp_time * 12 < room / reached) {
      b = solve_block(speed, reached, room / 2);
      slower = true;
    } else if (speed > reached && room / (ramp_time * 12) > reached) {
      b = solve_block(reached, std::min(speed, room / (ramp_time * 12)), room / 2);
    }
    if (b.jerk != 0) {
      std::size_t i = kAccelEnd + 1;
      append_block(i, b, slower);
      phases_[kChangeEnd].end.accel = 0;
    }
  }
  // The deceleration to the end, from the speed the change leaves.
  std::size_t i = kCruise;
  append(i, Shape::polynomial, 0, 0);
  end_speed = std::min(end_speed, phases_[kChangeEnd].end.speed);
  if (end_speed < phases_[kChangeEnd].end.speed) {
    append_block(i, solve_block(end_speed, phases_[kCruise].end.speed, end_distance - phases_[kCruise].end.distance),
                 true);
  } else {
    fill_from(kCruise + 1, kDecelEnd, kCruise);
  }
  phases_[kDecelEnd].end.accel = 0;
  phases_[kDecelEnd].end.speed = std::max(0.0, phases_[kDecelEnd].end.speed);
  extend_cruise_to(end_distance);
}

LegState LegProfile::evaluate(std::size_t i, double t) const {
  const Phase& prev = phases_[i - 1];
  const Phase& p = phases_[i];
  const LegState s = prev.end;
  const double tau = t - prev.end_time, d = p.end_time - prev.end_time, j = p.jerk;
  if (p.shape == Shape::polynomial)
    return {s.accel + j * tau, s.speed + s.accel * tau + 0.5 * j * tau * tau,
            s.distance + s.speed * tau + 0.5 * s.accel * tau * tau + j * tau * tau * tau * detail::kSixth};
  if (!(d > 0)) return s;
  // Jerk (j/2)(1 - cos(pi tau / d)) rising from 0 to j, or (j/2)(1 + cos)
  // falling from j to 0; integrated three times.
  const double k = d * detail::kInvPi, w = tau * p.per_k, sign = p.shape == Shape::rise ? -1.0 : 1.0;
  double sn, cs;
  sin_cos_0_pi(w, sn, cs);
  return {s.accel + 0.5 * j * (tau + sign * k * sn),
          s.speed + s.accel * tau + 0.5 * j * (0.5 * tau * tau - sign * k * k * (cs - 1)),
          s.distance + s.speed * tau + 0.5 * s.accel * tau * tau +
              0.5 * j * (tau * tau * tau * detail::kSixth + sign * k * k * tau - sign * k * k * k * sn)};
}

LegState LegProfile::at(double t) const {
  if (!built_) return {};
  if (mirrored_) {  // the deceleration read as the acceleration backwards
    bool back = false;
    const double x = into_acceleration(t, back);
    if (!(x > 0)) return {0, 0, back ? end_distance() : 0.0};
    const std::size_t i = accel_phase_at(x);
    if (i > kAccelEnd) return {0, phases_[kAccelEnd].end.speed, cruise_distance_at(t)};
    const LegState s = evaluate(i, x);
    return back ? LegState{-s.accel, s.speed, std::max(0.0, phases_[kDecelEnd].end.distance - s.distance)}
                : LegState{s.accel, s.speed, std::max(0.0, s.distance)};
  }
  const std::size_t i = phase_at(t);
  LegState s;
  if (i == 0 || i == kPhases) {
    const Phase& p = phases_[i == 0 ? 0 : kPhases - 1];
    const double tau = t - p.end_time;
    s = {p.end.accel, p.end.speed + p.end.accel * tau,
         p.end.distance + p.end.speed * tau + 0.5 * p.end.accel * tau * tau};
  } else {
    s = evaluate(i, t);
  }
  s.distance = std::max(0.0, s.distance);
  return s;
}

// Only a leg built from rest starts its acceleration at phase 1 from time 0
// (a change of speed may move the start): others ask at().
LegState LegProfile::accelerating_at(double t) const {
  if (!mirrored_ || !(t > 0)) return at(t);
  const std::size_t i = accel_phase_at(t);
  if (i > kAccelEnd) return at(t);
  LegState s = evaluate(i, t);
  s.distance = std::max(0.0, s.distance);
  return s;
}

double LegProfile::accelerating_distance_at(double t) const {
  if (!mirrored_ || !(t > 0)) return at(t).distance;
  const std::size_t i = accel_phase_at(t);
  if (i > kAccelEnd) return at(t).distance;
  return std::max(0.0, distance_in(i, t));
}

LegState LegProfile::decelerating_at(double t) const {
  if (!mirrored_) return at(duration() - t);
  const LegState s = accelerating_at(t);
  return {-s.accel, s.speed, std::max(0.0, end_distance() - s.distance)};
}

LegState LegProfile::peak_magnitudes(double& jerk) const {
  LegState peak;
  jerk = 0;
  if (!built_) return peak;
  if (mirrored_) {
    // From rest the acceleration block pulses its jerk up and down (phases
    // 1-3 at +jerk, 5-7 at -jerk), holds its largest acceleration in phase
    // kAccelHold and gains speed to its end; the deceleration repeats these
    // magnitudes and the leg ends farthest. (Equal to the scan below but
    // for rounding at phase ends: the blend search's bounds allow for it.)
    for (std::size_t i = 1; i <= 3; ++i) jerk = std::max(jerk, std::abs(phases_[i].jerk));
    peak.accel = std::abs(phases_[kAccelHold].end.accel);
    peak.speed = phases_[kAccelEnd].end.speed;
    peak.distance = std::abs(phases_[kDecelEnd].end.distance);
    return peak;
  }
  for (std::size_t i = 0; i < kPhases; ++i) {
    const Phase& p = phases_[i];
    jerk = std::max(jerk, std::abs(p.jerk));
    peak.accel = std::max(peak.accel, std::abs(p.end.accel));
    peak.speed = std::max(peak.speed, std::abs(p.end.speed));
    peak.distance = std::max(peak.distance, std::abs(p.end.distance));
  }
  return peak;
}

double LegProfile::peak_speed() const {
  double peak = 0;
  if (built_)  // a mirrored leg is fastest where it stops accelerating
    for (std::size_t i = 0; i <= (mirrored_ ? kAccelEnd : kPhases - 1); ++i)
      peak = std::max(peak, phases_[i].end.speed);
  return peak;
}

}  // namespace uavplan::autopilot
