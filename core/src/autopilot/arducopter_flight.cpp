#include "uavplan/autopilot/arducopter_flight.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>

namespace uavplan::autopilot {

namespace {

constexpr double kGravity = 9.80665;  // ArduPilot's GRAVITY_MSS

// The position loop's correction: proportional near the target, the speed
// that can still stop at `accel` farther out (ArduPilot's sqrt controller).
Vec2 sqrt_correction(const Vec2& error, double p, double accel, double dt) {
  const double e = error.norm();
  if (!(e > 0)) return Vec2::Zero();
  double out;
  if (!(accel > 0)) {
    out = p * e;
  } else if (!(p > 0)) {
    out = std::sqrt(2 * accel * e);
  } else {
    const double linear = accel / (p * p);
    out = e > linear ? std::sqrt(2 * accel * (e - linear / 2)) : p * e;
  }
  if (dt > 0) out = std::min(out, e / dt);
  return error * (out / e);
}

// The acceleration within the tilt limit, keeping the cross-track part
// first (ArduPilot's limit_accel_xy). Returns whether it was limited.
bool limit_accel(const Vec2& along, Vec2& accel, double limit) {
  if (accel.squaredNorm() <= limit * limit) return false;
  const double speed = along.norm();
  if (!(speed > 0)) {
    accel *= limit / accel.norm();
    return true;
  }
  const Vec2 u = along / speed;
  double forward = u.dot(accel);
  Vec2 cross = accel - u * forward;
  const double c = cross.norm();
  if (c > limit) {
    cross *= limit / c;
    forward = 0;
  } else {
    const double room = std::sqrt(limit * limit - c * c);
    forward = std::clamp(forward, -room, room);
  }
  accel = cross + u * forward;
  return true;
}

double lowpass_gain(double hz, double dt) {
  if (!(hz > 0)) return 1.0;
  const double rc = 1 / (2 * std::numbers::pi * hz);
  return dt / (dt + rc);
}

// The velocity loop: a PID on the filtered velocity error.
class VelocityPid {
 public:
  VelocityPid(const ArduCopterParams& p, double dt)
      : p_(p),
        dt_(dt),
        error_gain_(lowpass_gain(p.vel_xy_filter_hz, dt)),
        d_gain_(lowpass_gain(p.vel_xy_d_filter_hz, dt)) {}

  Vec2 update(const Vec2& error, const Vec2& limited_by) {
    error_ += error_gain_ * (error - error_);
    if (!started_) {
      previous_ = error_;
      started_ = true;
    }
    derivative_ += d_gain_ * ((error_ - previous_) / dt_ - derivative_);
    previous_ = error_;
    // No wind-up towards a limit the output already presses against.
    if (!(limited_by.squaredNorm() > 0) || error_.dot(limited_by) < 0) {
      integral_ += p_.vel_xy_i * error_ * dt_;
      const double n = integral_.norm();
      if (n > p_.vel_xy_imax) integral_ *= p_.vel_xy_imax / n;
    }
    return p_.vel_xy_p * error_ + integral_ + p_.vel_xy_d * derivative_;
  }

 private:
  const ArduCopterParams& p_;
  double dt_, error_gain_, d_gain_;
  Vec2 error_ = Vec2::Zero(), previous_ = Vec2::Zero(), derivative_ = Vec2::Zero(), integral_ = Vec2::Zero();
  bool started_ = false;
};

// Closest approach of the samples [first, last) to `point`: its time.
double closest_time(const std::vector<FlownSample>& s, std::size_t first, std::size_t last, const Vec3& point,
                    std::size_t* at) {
  double best = std::numeric_limits<double>::infinity(), when = s.empty() ? 0 : s[first].t;
  std::size_t where = first;
  for (std::size_t i = first; i + 1 < last; ++i) {
    const Vec3 d = s[i + 1].position - s[i].position;
    const double dd = d.squaredNorm();
    const double f = dd > 0 ? std::clamp((point - s[i].position).dot(d) / dd, 0.0, 1.0) : 0.0;
    const double dist = (s[i].position + f * d - point).norm();
    if (dist < best) {
      best = dist;
      when = s[i].t + f * (s[i + 1].t - s[i].t);
      where = i;
    }
  }
  if (at) *at = where;
  return when;
}

}  // namespace

double ArduCopterParams::snap() const {
  // ArduCopter: jerk pi / (2 max(ATC_INPUT_TC, 0.1)), halved.
  return nav.jerk * std::numbers::pi / (2 * std::max(input_tc_s, 0.1)) * 0.5;
}

FlownTrajectory fly(const WaypointMission& mission, const ArduCopterParams& params, const Airframe& airframe,
                    const Vec3& wind, const FlyOptions& options) {
  FlownTrajectory out;
  if (mission.points.size() < 2) return out;
  NavigationLimits limits = params.nav;
  limits.snap = params.snap();
  WaypointNavigator nav(mission, limits);
  const double dt = 1 / options.control_rate_hz;
  const double tilt_limit = kGravity * std::tan(params.angle_max_deg * std::numbers::pi / 180);
  const double track_tc = limits.jerk > 0 ? limits.accel_xy / limits.jerk : 1.0;
  const Vec3 goal = mission.points.back();
  const double last_leg = (mission.points.back() - mission.points[mission.points.size() - 2]).norm();
  const double rest_radius = std::max(0.25, std::min(2.0, last_leg / 2));
  const std::size_t legs = mission.points.size() - 1;

  VelocityPid pid(params, dt);
  Vec3 pos = mission.points.front(), vel = Vec3::Zero(), thrust = Vec3::Zero();
  NavigationTarget target{pos, Vec3::Zero(), Vec3::Zero()};
  Vec2 limit_vector = Vec2::Zero();
  double track_scale = 1, t = 0, leave = -1, rest = -1;
  std::vector<FlownSample> raw;
  raw.push_back({0, pos, vel, Vec3::Zero()});
  std::size_t rest_index = 0;
  const std::size_t delay_steps = static_cast<std::size_t>(std::lround(airframe.tilt_delay_s / dt));
  std::deque<Vec2> commanded(delay_steps, Vec2::Zero());
  for (long step = 1; t < options.max_time_s; ++step) {
    // ArduCopter slows the target's clock when the vehicle falls behind it.
    double scale = 1;
    const double target_speed = target.velocity.norm();
    if (target_speed > 0) {
      const Vec3 d = target.velocity / target_speed;
      scale =
          std::clamp(0.05 + (vel.dot(d) - params.pos_xy_p * (target.position - pos).dot(d)) / target_speed, 0.0, 1.0);
    }
    track_scale += (scale - track_scale) * (dt / track_tc);
    target = nav.advance(track_scale * dt, pos, t);

    const Vec2 correction = sqrt_correction((target.position - pos).head<2>(), params.pos_xy_p, limits.accel_xy, dt);
    const Vec2 vel_error = target.velocity.head<2>() + correction - vel.head<2>();
    Vec2 accel_xy = target.accel.head<2>() + pid.update(vel_error, limit_vector);
    const Vec2 unlimited = accel_xy;
    const bool limited = limit_accel(target.velocity.head<2>(), accel_xy, tilt_limit);
    limit_vector = limited ? unlimited : Vec2::Zero();
    const double vz = target.velocity.z() + params.pos_z_p * (target.position.z() - pos.z());
    const double accel_z = target.accel.z() + params.vel_z_p * (vz - vel.z());

    commanded.push_back(accel_xy);
    const Vec2 applied = commanded.front();
    commanded.pop_front();
    thrust.head<2>() += (applied - thrust.head<2>()) * (dt / airframe.tilt_lag_s);
    thrust.z() += (accel_z - thrust.z()) * (dt / airframe.lift_lag_s);
    const Vec3 air = vel - wind;
    const Vec3 drag =
        -(0.5 * airframe.air_density * airframe.drag_area_m2 * air.norm() + airframe.rotor_drag_ns_per_m) * air /
        airframe.mass_kg;
    Vec3 accel = thrust + drag;
    accel.z() = thrust.z();  // the altitude loop holds height whatever the drag
    const double speed_before = vel.norm();
    vel += accel * dt;
    pos += vel * dt;
    t = static_cast<double>(step) * dt;
    const double speed = vel.norm();
    if (rest < 0) {
      if (limited) out.tilt_saturated = true;
      out.max_tilt_deg = std::max(out.max_tilt_deg, std::atan(accel_xy.norm() / kGravity) * 180 / std::numbers::pi);
      if (leave < 0 && speed >= options.rest_speed_mps)
        leave = t - dt * (speed - options.rest_speed_mps) / std::max(speed - speed_before, 1e-12);
    }
    if (step % options.sample_every == 0) {
      raw.push_back({t, pos, vel, accel});
      if (options.target_track) options.target_track->push_back(target.position);
    }
    if (rest >= 0) {
      // Past rest only to time the goal's closest approach, as the corpus does.
      if (nav.done() && t >= nav.reached_s().back() + 3.0) break;
      if (t > rest + 10.0) break;
      continue;
    }
    const bool last_leg_flown = legs < 2 || nav.reached_s().size() + 1 >= legs;
    // At rest: slower than rest_speed near the goal once the last leg is
    // under way (the corpus's rule: the first downward crossing; where the
    // vehicle was already that slow, now).
    if (leave >= 0 && last_leg_flown && speed < options.rest_speed_mps && (pos - goal).norm() < rest_radius) {
      rest = speed_before >= options.rest_speed_mps
                 ? t - dt * (options.rest_speed_mps - speed) / std::max(speed_before - speed, 1e-12)
                 : t;
      if (step % options.sample_every != 0) raw.push_back({t, pos, vel, accel});
      rest_index = raw.size();
      if (!options.waypoint_times) break;
    }
  }
  out.completed = rest >= 0;
  if (leave < 0) leave = 0;
  if (rest < 0) {
    rest = t;
    rest_index = raw.size();
  }
  out.duration_s = rest - leave;
  std::size_t first_kept = 0;
  while (first_kept + 1 < raw.size() && raw[first_kept + 1].t <= leave) ++first_kept;
  std::vector<FlownSample> tail;
  for (std::size_t i = first_kept; i < raw.size(); ++i) {
    FlownSample s = raw[i];
    s.t -= leave;
    (i < rest_index ? out.samples : tail).push_back(s);
  }
  for (double r : nav.reached_s()) out.reached_s.push_back(r - leave);
  if (options.waypoint_times) {
    // Each waypoint's closest approach, searched from the previous one's up
    // to the next one's reaching, the goal's up to 3 s past its own (the
    // corpus's windows).
    std::vector<FlownSample> all = out.samples;
    all.insert(all.end(), tail.begin(), tail.end());
    out.waypoint_times_s.push_back(0);
    std::size_t from = 0;
    for (std::size_t k = 1; k < mission.points.size(); ++k) {
      double until = std::numeric_limits<double>::infinity();
      if (k < out.reached_s.size())
        until = out.reached_s[k];
      else if (k == out.reached_s.size())
        until = out.reached_s[k - 1] + 3.0;
      std::size_t last = from;
      while (last < all.size() && all[last].t <= until) ++last;
      last = std::min(all.size(), last + 1);
      std::size_t at = from;
      out.waypoint_times_s.push_back(closest_time(all, from, last, mission.points[k], &at));
      from = at;
    }
  }
  return out;
}

}  // namespace uavplan::autopilot
