#include "uavplan/autopilot/target_timeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavplan::autopilot {

namespace {
constexpr double kLimitTolerance = 1e-5;  // as WaypointNavigator: "at the limit" passes
constexpr double kScanStepS = 0.05;       // the blend search's coarse step, then bisection
constexpr double kResolutionS = 0.0025;   // ArduCopter's loop period
constexpr double kSkipSlack = 1e-9;       // of a failing test's margin, for rounding

// sqrt(squared) < limit, exactly as that comparison decides it: the squares
// decide it unless they are within 1e-12 of each other (a square root is
// correctly rounded and monotone), and most blends pass their first check,
// where no other use of the lengths follows.
bool length_below(double squared, double limit) {
  if (!(limit > 0)) return false;
  const double limit2 = limit * limit;
  if (squared < limit2 * (1 - 1e-12)) return true;
  if (squared > limit2 * (1 + 1e-12)) return false;
  return std::sqrt(squared) < limit;
}
}  // namespace

TargetTimeline::TargetTimeline(const WaypointMission& mission, const NavigationLimits& limits) {
  reset(mission, limits);
}

void TargetTimeline::reset(const WaypointMission& mission, const NavigationLimits& limits) {
  limits_ = limits;
  const std::size_t n = mission.points.size() < 2 ? 0 : mission.points.size() - 1;
  double speed = limits.speed_xy;
  legs_.resize(n);
  midpoints_.assign(n, {});
  for (std::size_t k = 0; k < n; ++k) {
    if (k < mission.speed_commands.size() && mission.speed_commands[k] && *mission.speed_commands[k] > 0)
      speed = *mission.speed_commands[k];
    TimedLeg& leg = legs_[k];  // reused: every field is set here
    leg.origin = mission.points[k];
    leg.unit = Vec3::Zero();
    leg.start = 0;
    const Vec3 delta = mission.points[k + 1] - mission.points[k];
    const double length = delta.norm();
    LegLimits l;
    if (length > 0) {
      leg.unit = delta * (1 / length);
      const double h = delta.head<2>().norm(), v = delta.z();
      l.snap = limits.snap;
      l.jerk = limits.jerk;
      const LegSlope slope = leg_slope(h, v, length);
      l.speed = directional_limit(slope, speed, limits.speed_up, limits.speed_down);
      l.accel = directional_limit(slope, limits.accel_xy, limits.accel_z, limits.accel_z);
    }
    leg.profile.reset(length, l);
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    // A hold stops the vehicle at the waypoint: no blend into the next leg.
    const double hold = k < mission.holds_s.size() ? std::max(0.0, mission.holds_s[k]) : 0.0;
    legs_[k + 1].start = legs_[k].start + (hold > 0 ? legs_[k].profile.duration() + hold : blend_start(k));
  }
}

std::array<double, 4> TargetTimeline::blend_limits(std::size_t k) const {
  return {limits_.wp_radius, std::min(legs_[k].profile.limits().speed, legs_[k + 1].profile.limits().speed),
          limits_.accel_corner * (1 + kLimitTolerance), limits_.accel_z * (1 + kLimitTolerance)};
}

TargetTimeline::BlendCheck TargetTimeline::blend_check(std::size_t k, double elapsed,
                                                       const std::array<double, 4>& limit) const {
  const TimedLeg &a = legs_[k], &b = legs_[k + 1];
  // Both legs at `half` from the blend's ends: within leg a's deceleration
  // and leg b's acceleration (blend_start() begins no earlier).
  const double half = 0.5 * (a.profile.duration() - elapsed);
  const LegState sa = a.profile.decelerating_at(half), sb = b.profile.accelerating_at(half);
  const Vec3 delta = a.unit * a.profile.length();
  const Vec3 p = a.unit * sa.distance - delta + b.unit * sb.distance;
  const Vec3 v = a.unit * sa.speed + b.unit * sb.speed;
  const Vec3 acc = a.unit * sa.accel + b.unit * sb.accel;
  BlendCheck out;
  out.midpoint = {sa.distance, sb.distance};
  out.measured = {p.squaredNorm(), v.squaredNorm(), acc.head<2>().squaredNorm(), std::abs(acc.z())};
  out.limit = limit;
  out.allowed = length_below(out.measured[0], out.limit[0]) && length_below(out.measured[1], out.limit[1]) &&
                length_below(out.measured[2], out.limit[2]) && out.measured[3] < out.limit[3];
  return out;
}

std::array<double, 4> TargetTimeline::BlendCheck::excess() const {
  return {std::sqrt(measured[0]) - limit[0], std::sqrt(measured[1]) - limit[1], std::sqrt(measured[2]) - limit[2],
          measured[3] - limit[3]};
}

// The blend's midpoint samples leg a at (duration + e) / 2 and leg b at
// (duration - e) / 2: per second of e each quantity blend_check() tests
// changes at most by half the two legs' peak rates, along the legs'
// directions. So a test failing by more than that rate times the time to a
// later scan point fails there too: the search skips such points without
// evaluating them, on the same grid, and finds the same start.
std::array<double, 4> TargetTimeline::blend_rates(std::size_t k) const {
  const TimedLeg &a = legs_[k], &b = legs_[k + 1];
  double jerk_a = 0, jerk_b = 0;
  const LegState pa = a.profile.peak_magnitudes(jerk_a), pb = b.profile.peak_magnitudes(jerk_b);
  const double ha = a.unit.head<2>().norm(), hb = b.unit.head<2>().norm();
  constexpr double kSafety = 0.5 * (1 + 1e-6);
  return {kSafety * (pa.speed + pb.speed), kSafety * (pa.accel + pb.accel), kSafety * (ha * jerk_a + hb * jerk_b),
          kSafety * (std::abs(a.unit.z()) * jerk_a + std::abs(b.unit.z()) * jerk_b)};
}

double TargetTimeline::blend_start(std::size_t k) const {
  const TimedLeg &a = legs_[k], &b = legs_[k + 1];
  const double duration = a.profile.duration();
  if (a.profile.empty() || b.profile.empty()) return duration;  // an empty leg stops the vehicle
  const double lo = std::max(a.profile.decel_start(), duration - b.profile.accel_end());
  if (lo >= duration) return duration;
  const std::array<double, 4> limit = blend_limits(k);  // the same at every probe
  BlendCheck check = blend_check(k, lo, limit);
  if (check.allowed) {
    midpoints_[k] = check.midpoint;
    return lo;
  }
  const std::array<double, 4> rates = blend_rates(k);
  std::array<double, 4> per_rate{};  // multiplied, not divided: this is the inner loop
  for (std::size_t i = 0; i < rates.size(); ++i) per_rate[i] = rates[i] > 0 ? 1 / rates[i] : 0.0;
  // How long after `checked` a test is sure to fail still.
  auto failing_for = [&](const BlendCheck& c) {
    const std::array<double, 4> excess = c.excess();
    double horizon = 0;
    for (std::size_t i = 0; i < rates.size(); ++i) {
      const double margin = excess[i] - kSkipSlack;
      if (!(margin > 0)) continue;
      horizon = std::max(horizon, rates[i] > 0 ? margin * per_rate[i] : std::numeric_limits<double>::infinity());
    }
    return horizon;
  };
  // And how long before a passing check every test is sure to pass still.
  auto passing_for = [&](const BlendCheck& c) {
    const std::array<double, 4> excess = c.excess();
    double horizon = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < rates.size(); ++i)
      if (rates[i] > 0) horizon = std::min(horizon, std::max(0.0, -excess[i] - kSkipSlack) * per_rate[i]);
    return horizon;
  };
  double failed = lo, checked = lo, horizon = failing_for(check);
  for (double e = lo + kScanStepS;; e += kScanStepS) {
    const double at = std::min(e, duration);
    if (!(at - checked < horizon)) {
      check = blend_check(k, at, limit);
      if (check.allowed) {
        // Bisection between the last failing and the first passing scan
        // point; a probe the bounds decide (fails after a failing check,
        // passes before a passing one) is not evaluated.
        double passed = at, measured = at, pass_from = at - passing_for(check);
        BlendMidpoint midpoint = check.midpoint;
        while (passed - failed > kResolutionS) {
          const double mid = 0.5 * (failed + passed);
          if (mid - checked < horizon) {
            failed = mid;
          } else if (mid > pass_from) {
            passed = mid;
          } else {
            const BlendCheck c = blend_check(k, mid, limit);
            if (c.allowed) {
              passed = measured = mid;
              midpoint = c.midpoint;
              pass_from = mid - passing_for(c);
            } else {
              failed = checked = mid;
              horizon = failing_for(c);
            }
          }
        }
        midpoints_[k] = measured == passed ? midpoint : blend_check(k, passed, limit).midpoint;
        return passed;
      }
      checked = at;
      horizon = failing_for(check);
    }
    failed = at;
    if (at >= duration) return duration;
  }
}

NavigationTarget TargetTimeline::at(double t) const {
  NavigationTarget out;
  if (legs_.empty()) return out;
  out.position = legs_.front().origin;
  for (const TimedLeg& leg : legs_) {
    if (t <= leg.start) break;
    if (leg.profile.empty()) continue;
    const LegState s = leg.profile.at(std::min(t - leg.start, leg.profile.duration()));
    out.position += leg.unit * s.distance;
    if (t < leg.end()) {
      out.velocity += leg.unit * s.speed;
      out.accel += leg.unit * s.accel;
    }
  }
  return out;
}

}  // namespace uavplan::autopilot
