#include "uavplan/autopilot/waypoint_navigator.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan::autopilot {

namespace {
// ArduCopter compares the blend's acceleration with its limits in single
// precision, where an acceleration held at its limit rounds either side of
// it; flown in SITL, such corners blend. So "at the limit" passes.
constexpr double kLimitTolerance = 1e-5;
}  // namespace

NavigationTarget WaypointNavigator::Leg::at(double t) const {
  if (profile.empty()) return {};
  const LegState s = profile.at(t);
  return {unit * s.distance, unit * s.speed, unit * s.accel};
}

WaypointNavigator::WaypointNavigator(const WaypointMission& mission, const NavigationLimits& limits)
    : mission_(mission), limits_(limits), speed_xy_(limits.speed_xy) {
  if (mission_.points.size() < 2) {
    done_ = true;
    if (!mission_.points.empty()) origin_ = mission_.points.front();
    return;
  }
  start_from_rest(0);
}

bool WaypointNavigator::is_fast(std::size_t k) const {
  const std::size_t legs = mission_.points.size() - 1;
  const double hold = k < mission_.holds_s.size() ? mission_.holds_s[k] : 0.0;
  return k + 1 < legs && !(hold > 0);
}

WaypointNavigator::Leg WaypointNavigator::make_leg(std::size_t k) const {
  Leg leg;
  leg.delta = mission_.points[k + 1] - mission_.points[k];
  const double length = leg.delta.norm();
  if (!(length > 0)) return leg;
  leg.unit = leg.delta / length;
  const double horizontal = leg.delta.head<2>().norm(), vertical = leg.delta.z();
  LegLimits l;
  l.snap = limits_.snap;
  l.jerk = limits_.jerk;
  const LegSlope slope = leg_slope(horizontal, vertical);
  l.speed = directional_limit(slope, speed_xy_, limits_.speed_up, limits_.speed_down);
  l.accel = directional_limit(slope, limits_.accel_xy, limits_.accel_z, limits_.accel_z);
  leg.profile = LegProfile(length, l);
  leg.accel_z = limits_.accel_z;
  return leg;
}

void WaypointNavigator::change_speed(std::size_t k) {
  if (k >= mission_.speed_commands.size() || !mission_.speed_commands[k]) return;
  const double speed = *mission_.speed_commands[k];
  if (!(speed > 0) || speed == speed_xy_) return;
  speed_xy_ = speed;
  for (Leg* leg : {&this_, &next_}) {
    if (leg->profile.empty()) continue;
    const double along =
        directional_limit(leg->delta.head<2>().norm(), leg->delta.z(), speed_xy_, limits_.speed_up, limits_.speed_down);
    leg->profile.change_speed(along, leg->elapsed);
  }
}

void WaypointNavigator::start_from_rest(std::size_t k) {
  k_ = k;
  change_speed(k);
  origin_ = mission_.points[k];
  prev_ = Leg{};
  this_ = make_leg(k);
  fast_ = is_fast(k);
  next_ = fast_ ? make_leg(k + 1) : Leg{};
}

void WaypointNavigator::pass_fast_waypoint() {
  ++k_;
  change_speed(k_);  // DO_CHANGE_SPEED runs before the next waypoint's command
  origin_ += this_.delta;
  prev_ = this_;
  this_ = next_.finished() ? make_leg(k_) : next_;
  fast_ = is_fast(k_);
  next_ = fast_ ? make_leg(k_ + 1) : Leg{};
}

// The blend starts once its midpoint (half the time this leg has left) lies
// within WPNAV_RADIUS of the waypoint, moves slower than either leg's speed
// limit and accelerates within the corner and vertical limits.
bool WaypointNavigator::blend_may_start() const {
  const double half = 0.5 * this_.remaining();
  NavigationTarget a = this_.at(this_.elapsed + half);
  a.position -= this_.delta;
  const NavigationTarget b = next_.at(half);
  const Vec3 p = a.position + b.position, v = a.velocity + b.velocity, acc = a.accel + b.accel;
  auto speed_limit = [](const Leg& l) { return l.profile.empty() ? 0.0 : l.profile.limits().speed; };
  const double speed_min = std::min(speed_limit(this_), speed_limit(next_));
  const double accel_z = std::min(this_.accel_z, next_.accel_z);
  return p.norm() < limits_.wp_radius && v.norm() < speed_min &&
         acc.head<2>().norm() < limits_.accel_corner * (1 + kLimitTolerance) &&
         std::abs(acc.z()) < accel_z * (1 + kLimitTolerance);
}

NavigationTarget WaypointNavigator::advance(double dt, const Vec3& vehicle, double now) {
  const std::size_t legs = mission_.points.size() - 1;
  if (done_) return {mission_.points.back(), Vec3::Zero(), Vec3::Zero()};
  if (hold_left_ >= 0) {
    hold_left_ -= dt;
    const Vec3 here = origin_ + this_.delta;
    if (hold_left_ < 0) start_from_rest(k_ + 1);
    return {here, Vec3::Zero(), Vec3::Zero()};
  }
  // The previous leg adds its last stretch while the blend lasts; once over
  // it sits at its end, which is this leg's origin, and adds nothing.
  NavigationTarget from_prev;
  if (!prev_.profile.empty() && !prev_.finished()) {
    prev_.advance(dt);
    from_prev = prev_.at(prev_.elapsed);
    from_prev.position -= prev_.delta;
  }
  this_.advance(dt);
  const NavigationTarget from_this = this_.at(this_.elapsed);
  NavigationTarget target{origin_ + from_prev.position + from_this.position, from_prev.velocity + from_this.velocity,
                          from_prev.accel + from_this.accel};
  auto add_next = [&] {
    next_.advance(dt);
    const NavigationTarget n = next_.at(next_.elapsed);
    target.position += n.position;
    target.velocity += n.velocity;
    target.accel += n.accel;
  };
  bool finished = this_.finished();
  if (fast_ && next_.elapsed == 0 && this_.elapsed >= this_.profile.decel_start() &&
      this_.remaining() <= next_.profile.accel_end()) {
    if (blend_may_start()) add_next();
  } else if (next_.elapsed > 0) {
    add_next();
    if (next_.elapsed >= this_.remaining()) finished = true;  // past the middle of the turn
  }
  if (!finished) return target;
  if (fast_) {
    reached_.push_back(now);
    pass_fast_waypoint();
    return target;
  }
  // A waypoint the vehicle stops at counts once the vehicle is within WPNAV_RADIUS.
  if ((vehicle - mission_.points[k_ + 1]).norm() > limits_.wp_radius) return target;
  reached_.push_back(now);
  if (k_ + 1 >= legs) {
    done_ = true;
  } else {
    hold_left_ = k_ < mission_.holds_s.size() ? mission_.holds_s[k_] : 0.0;
    if (!(hold_left_ > 0)) {
      hold_left_ = -1;
      start_from_rest(k_ + 1);
    }
  }
  return target;
}

}  // namespace uavplan::autopilot
