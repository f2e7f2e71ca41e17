#include "uavplan/autopilot/target_timeline.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan::autopilot {

namespace {
constexpr double kLimitTolerance = 1e-5;  // as WaypointNavigator: "at the limit" passes
constexpr double kScanStepS = 0.05;       // the blend search's coarse step, then bisection
constexpr double kResolutionS = 0.0025;   // ArduCopter's loop period
}  // namespace

TargetTimeline::TargetTimeline(const WaypointMission& mission, const NavigationLimits& limits) : limits_(limits) {
  const std::size_t n = mission.points.size() < 2 ? 0 : mission.points.size() - 1;
  double speed = limits.speed_xy;
  legs_.resize(n);
  fast_.resize(n);
  accel_z_.assign(n, limits.accel_z);
  for (std::size_t k = 0; k < n; ++k) {
    if (k < mission.speed_commands.size() && mission.speed_commands[k] && *mission.speed_commands[k] > 0)
      speed = *mission.speed_commands[k];
    TimedLeg& leg = legs_[k];
    leg.origin = mission.points[k];
    const Vec3 delta = mission.points[k + 1] - mission.points[k];
    const double length = delta.norm();
    if (length > 0) {
      leg.unit = delta / length;
      const double h = delta.head<2>().norm(), v = delta.z();
      LegLimits l;
      l.snap = limits.snap;
      l.jerk = limits.jerk;
      l.speed = directional_limit(h, v, speed, limits.speed_up, limits.speed_down);
      l.accel = directional_limit(h, v, limits.accel_xy, limits.accel_z, limits.accel_z);
      leg.profile = LegProfile(length, l);
    }
    const double hold = k < mission.holds_s.size() ? mission.holds_s[k] : 0.0;
    fast_[k] = k + 1 < n && !(hold > 0);
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double hold = k < mission.holds_s.size() ? std::max(0.0, mission.holds_s[k]) : 0.0;
    legs_[k + 1].start = legs_[k].start + (fast_[k] ? blend_start(k) : legs_[k].profile.duration() + hold);
  }
}

bool TargetTimeline::blend_allowed(std::size_t k, double elapsed) const {
  const TimedLeg &a = legs_[k], &b = legs_[k + 1];
  const double half = 0.5 * (a.profile.duration() - elapsed);
  const LegState sa = a.profile.at(elapsed + half), sb = b.profile.at(half);
  const Vec3 delta = a.unit * a.profile.length();
  const Vec3 p = a.unit * sa.distance - delta + b.unit * sb.distance;
  const Vec3 v = a.unit * sa.speed + b.unit * sb.speed;
  const Vec3 acc = a.unit * sa.accel + b.unit * sb.accel;
  const double speed_min = std::min(a.profile.limits().speed, b.profile.limits().speed);
  return p.norm() < limits_.wp_radius && v.norm() < speed_min &&
         acc.head<2>().norm() < limits_.accel_corner * (1 + kLimitTolerance) &&
         std::abs(acc.z()) < std::min(accel_z_[k], accel_z_[k + 1]) * (1 + kLimitTolerance);
}

double TargetTimeline::blend_start(std::size_t k) const {
  const TimedLeg &a = legs_[k], &b = legs_[k + 1];
  const double duration = a.profile.duration();
  if (a.profile.empty() || b.profile.empty()) return duration;  // an empty leg stops the vehicle
  const double lo = std::max(a.profile.decel_start(), duration - b.profile.accel_end());
  if (lo >= duration) return duration;
  if (blend_allowed(k, lo)) return lo;
  double failed = lo;
  for (double e = lo + kScanStepS;; e += kScanStepS) {
    const double at = std::min(e, duration);
    if (blend_allowed(k, at)) {
      double passed = at;
      while (passed - failed > kResolutionS) {
        const double mid = 0.5 * (failed + passed);
        (blend_allowed(k, mid) ? passed : failed) = mid;
      }
      return passed;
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
