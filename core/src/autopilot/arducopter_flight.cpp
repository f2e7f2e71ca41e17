#include "uavplan/autopilot/arducopter_flight.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

namespace uavplan::autopilot {

namespace {

constexpr double kGravity = 9.80665;  // ArduPilot's GRAVITY_MSS

// ArduPilot's sqrt controller: the correction (a rate) for an error,
// proportional at `p` near zero, farther out the rate that can still stop
// at `accel`; with `dt` > 0 never more than closes the error in one step.
// The limits are fixed once: it runs every control step.
class SqrtController {
 public:
  SqrtController(double p, double accel, double dt)
      : p_(p), accel_(accel), linear_(accel > 0 && p > 0 ? accel / (p * p) : 0), inv_dt_(dt > 0 ? 1 / dt : 0) {}

  [[nodiscard]] double operator()(double error) const {
    const double e = std::abs(error);
    double out;
    if (!(accel_ > 0))
      out = p_ * e;
    else if (!(p_ > 0))
      out = std::sqrt(2 * accel_ * e);
    else
      out = e > linear_ ? std::sqrt(2 * accel_ * (e - linear_ / 2)) : p_ * e;
    if (inv_dt_ > 0) out = std::min(out, e * inv_dt_);
    return error < 0 ? -out : out;
  }
  /// Along the error's direction (the position loop's correction).
  [[nodiscard]] Vec2 operator()(const Vec2& error) const {
    const double e2 = error.squaredNorm();
    // Within the proportional region no root is needed (the common case).
    if (inv_dt_ == 0 && accel_ > 0 && p_ > 0 && e2 <= linear_ * linear_) return error * p_;
    const double e = std::sqrt(e2);
    if (!(e > 0)) return Vec2::Zero();
    return error * ((*this)(e) / e);
  }

 private:
  double p_, accel_, linear_, inv_dt_;
};

// The heading the attitude controller holds (WP_YAW_BEHAVIOR 2: along the
// target's velocity), shaped as ArduPilot shapes it: the turn rate fed
// forward, the error closed at 1/ATC_INPUT_TC, the rate within ATC_SLEW_YAW
// and its change within ATC_ACCEL_Y_MAX. Kept as the nose's unit vector in
// the horizontal plane (east, north).
class HeadingShaper {
 public:
  HeadingShaper(const ArduCopterParams& p, double dt)
      : p_(1 / std::max(p.input_tc_s, 0.01)),
        slew_(p.yaw_slew_dps * std::numbers::pi / 180),
        accel_(p.yaw_accel_max_dss * std::numbers::pi / 180),
        dt_(dt),
        correct_(p_, accel_, dt) {}

  // `velocity`, `accel`: the navigation target's; `moving`: fast enough
  // for the heading to follow it (5 % of WPNAV_SPEED).
  const Vec2& update(const Vec2& velocity, const Vec2& accel, double moving) {
    const double speed2 = velocity.squaredNorm();
    double error = 0, rate_ff = 0;
    if (speed2 > moving * moving) {
      const double cross = nose_.x() * velocity.y() - nose_.y() * velocity.x();
      error = std::atan2(cross, nose_.dot(velocity));
      rate_ff = std::clamp((velocity.x() * accel.y() - velocity.y() * accel.x()) / speed2, -slew_, slew_);
    }
    const double want = std::clamp(rate_ff + correct_(error), -slew_, slew_);
    rate_ = std::clamp(want, rate_ - accel_ * dt_, rate_ + accel_ * dt_);
    const double turn = rate_ * dt_;
    nose_ += turn * Vec2(-nose_.y(), nose_.x());
    nose_.normalize();
    return nose_;
  }
  void reset(const Vec2& nose) {
    if (nose.norm() > 0) nose_ = nose.normalized();
  }

 private:
  double p_, slew_, accel_, dt_;
  SqrtController correct_;
  Vec2 nose_ = Vec2(0, 1);
  double rate_ = 0;
};

// The lean the airframe attains (as tan(tilt) along east and north: the
// horizontal acceleration per g): ArduPilot's attitude target moves towards
// the lean the position controller asks at 1/ATC_INPUT_TC with its angular
// acceleration within ATC_ACCEL_R/P_MAX (input shaping), and the airframe
// follows the target through the rate loop: the target's rate fed forward,
// the error closed at ATC_ANG_RLL_P, the rate attained with a first-order lag.
class AttitudeModel {
 public:
  AttitudeModel(const ArduCopterParams& p, const Airframe& a, double dt)
      : p_(1 / std::max(p.input_tc_s, 0.01)),
        accel_(p.roll_pitch_accel_max_dss * std::numbers::pi / 180),
        linear_(accel_ / (p_ * p_)),
        inv_dt_(1 / dt),
        angle_p_(p.angle_p),
        rate_gain_(a.tilt_lag_s > 0 ? std::min(1.0, dt / a.tilt_lag_s) : 1.0),
        dt_(dt) {}

  // `lean`: the asked horizontal acceleration per g. Returns the attained
  // one. Worked in the lean (tan of the tilt) rather than the angle: the
  // same for small tilts; the angular acceleration limit, which rarely
  // binds, is taken as a limit on the lean's.
  Vec2 update(const Vec2& lean) {
    const Vec2 error = lean - target_;
    Vec2 rate = p_ * error;  // the proportional region, where the shaping almost always is
    if (error.cwiseAbs().maxCoeff() > linear_) {
      for (int i = 0; i < 2; ++i) {
        const double e = std::abs(error[i]);
        if (e <= linear_) continue;
        rate[i] = std::min(std::sqrt(2 * accel_ * (e - linear_ / 2)), e * inv_dt_);
        if (error[i] < 0) rate[i] = -rate[i];
      }
    }
    const double step = accel_ * dt_;
    target_rate_ = rate.array().max(target_rate_.array() - step).min(target_rate_.array() + step).matrix();
    target_ += target_rate_ * dt_;
    rate_ += (target_rate_ + angle_p_ * (target_ - tilt_) - rate_) * rate_gain_;
    tilt_ += rate_ * dt_;
    return tilt_;
  }

 private:
  double p_, accel_, linear_, inv_dt_, angle_p_, rate_gain_, dt_;
  Vec2 target_ = Vec2::Zero(), target_rate_ = Vec2::Zero(), tilt_ = Vec2::Zero(), rate_ = Vec2::Zero();
};

double lowpass_gain(double hz, double dt) {
  if (!(hz > 0)) return 1.0;
  const double rc = 1 / (2 * std::numbers::pi * hz);
  return dt / (dt + rc);
}

// ArduPilot's vertical chain (AC_PosControl::update_U_controller): the
// height error to a climb rate (sqrt controller, P PSC_POSZ_P, within
// WPNAV_ACCEL_Z), the climb-rate error (filtered at 5 Hz) to an acceleration
// (P PSC_VELZ_P), the acceleration error against the measured one (filtered
// at 20 Hz) to throttle (PSC_ACCZ_P, PSC_ACCZ_I about MOT_THST_HOVER), the
// throttle raised by 1/cos(tilt) (at most 10x) and smoothed at 2 Hz by the motors. Returns
// the thrust per unit mass along the thrust axis.
class VerticalController {
 public:
  VerticalController(const ArduCopterParams& p, double accel_limit, double dt)
      : p_(p),
        correct_(p.pos_z_p, accel_limit, 0),
        dt_(dt),
        vel_gain_(lowpass_gain(5.0, dt)),
        accel_gain_(lowpass_gain(20.0, dt)),
        throttle_gain_(lowpass_gain(2.0, dt)),
        // Throttle is thrust per hover thrust times the hover throttle; the
        // PID's gains are throttle per 1000 cm/s^2.
        to_accel_(kGravity / p.hover_throttle) {}

  double update(const NavigationTarget& target, double z, double vz, double accel_z, double sec_tilt) {
    const double climb = target.velocity.z() + correct_(target.position.z() - z);
    vel_error_ += vel_gain_ * (climb - vz - vel_error_);
    const double want = target.accel.z() + p_.vel_z_p * vel_error_;
    accel_error_ += accel_gain_ * (want - accel_z - accel_error_);
    integral_ += p_.accel_z_i * 0.1 * accel_error_ * dt_;
    const double throttle = p_.hover_throttle + p_.accel_z_p * 0.1 * accel_error_ + integral_;
    boosted_ += throttle_gain_ * (throttle * std::min(sec_tilt, 10.0) - boosted_);
    return std::max(0.0, boosted_ * to_accel_);
  }

 private:
  const ArduCopterParams& p_;
  SqrtController correct_;
  double dt_, vel_gain_, accel_gain_, throttle_gain_, to_accel_;
  double vel_error_ = 0, accel_error_ = 0, integral_ = 0;
  double boosted_ = 0;

 public:
  void start() { boosted_ = p_.hover_throttle; }
};

// The airframe's drag (N) at airspeed `air` with the thrust along `up` (unit)
// of `thrust` newtons, the nose towards `heading` (a unit vector east, north; SITL's multicopter law).
Vec3 drag_force(const Airframe& a, const Vec3& air, const Vec3& up, double thrust, const Vec2& heading) {
  // Body axes: up, the nose's direction levelled into the rotor plane, and across.
  Vec3 nose(heading.x(), heading.y(), 0);
  nose -= up * up.dot(nose);
  const double n = nose.norm();
  nose = n > 1e-9 ? Vec3(nose / n) : Vec3(up.unitOrthogonal());
  const Vec3 side = up.cross(nose);
  const double q = 0.5 * a.air_density * a.drag_area_m2;
  Vec3 drag = Vec3::Zero();
  for (const Vec3& axis : {nose, side, up}) {
    const double u = air.dot(axis);
    drag -= q * u * std::abs(u) * axis;
  }
  const double hover = a.mass_kg * kGravity;
  drag -= a.rotor_drag_ns_per_m * std::sqrt(std::max(thrust, 0.0) / hover) * air;
  return drag;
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

// The velocity loop: a PID on the filtered velocity error.
class VelocityPid {
 public:
  VelocityPid(const ArduCopterParams& p, double dt)
      : p_(p),
        dt_(dt),
        inv_dt_(1 / dt),
        error_gain_(lowpass_gain(p.vel_xy_filter_hz, dt)),
        d_gain_(lowpass_gain(p.vel_xy_d_filter_hz, dt)) {}

  Vec2 update(const Vec2& error, const Vec2& limited_by) {
    error_ += error_gain_ * (error - error_);
    if (!started_) {
      previous_ = error_;
      started_ = true;
    }
    derivative_ += d_gain_ * ((error_ - previous_) * inv_dt_ - derivative_);
    previous_ = error_;
    // AC_PID_2D's anti-windup: while the output presses against a limit,
    // the integrator may turn towards the error but not grow along it.
    const Vec2 delta = p_.vel_xy_i * error_ * dt_;
    if (delta.dot(limited_by) > 0) {
      const double before = integral_.squaredNorm();
      integral_ += delta;
      const double after = integral_.squaredNorm();
      if (after > before) integral_ *= std::sqrt(before / after);
    } else {
      integral_ += delta;
    }
    const double n = integral_.squaredNorm();
    if (n > p_.vel_xy_imax * p_.vel_xy_imax) integral_ *= p_.vel_xy_imax / std::sqrt(n);
    return p_.vel_xy_p * error_ + integral_ + p_.vel_xy_d * derivative_;
  }

 private:
  const ArduCopterParams& p_;
  double dt_, inv_dt_, error_gain_, d_gain_;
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
  const double track_tc = limits.jerk > 0 ? limits.accel_xy / limits.jerk : 1.0, track_gain = dt / track_tc;
  const double inv_mass = 1 / airframe.mass_kg;
  const Vec3 goal = mission.points.back();
  const double last_leg = (mission.points.back() - mission.points[mission.points.size() - 2]).norm();
  const double rest_radius = std::max(0.25, std::min(2.0, last_leg / 2));
  const std::size_t legs = mission.points.size() - 1;

  const SqrtController position_p(params.pos_xy_p, limits.accel_xy, 0);
  VelocityPid pid(params, dt);
  // The heading and the drag change slowly: they are worked out every
  // kSlowSteps control steps (100 Hz at 400 Hz) and held in between.
  constexpr long kSlowSteps = 4;
  HeadingShaper heading(params, dt * kSlowSteps);
  // The wind where the vehicle is (SITL's height profile, if asked).
  const auto wind_at = [&](double z) -> Vec3 {
    const double below = options.wind_sqrt_below_m, h = std::max(0.0, z + airframe.home_height_m);
    return below > 0 && h < below ? Vec3(wind * std::sqrt(h / below)) : wind;
  };
  Vec3 drag_accel = Vec3::Zero(), wind_here = wind_at(mission.points.front().z());
  AttitudeModel attitude(params, airframe, dt);
  VerticalController vertical(params, limits.accel_z, dt);
  vertical.start();
  Vec3 accel_measured = Vec3::Zero();
  if (mission.points.size() > 1) {
    const Vec3 first = mission.points[1] - mission.points[0];
    heading.reset(first.head<2>());
  }
  Vec3 pos = mission.points.front(), vel = Vec3::Zero();
  NavigationTarget target{pos, Vec3::Zero(), Vec3::Zero()};
  Vec2 limit_vector = Vec2::Zero();
  double track_scale = 1, t = 0, leave = -1, rest = -1, max_accel2 = 0, speed2 = 0;
  const double rest2 = options.rest_speed_mps * options.rest_speed_mps;
  double land_rate = 0, land_drop = 0;
  std::vector<FlownSample> raw;
  raw.push_back({0, pos, vel, Vec3::Zero()});
  std::size_t rest_index = 0;
  const std::size_t delay_steps = static_cast<std::size_t>(std::lround(airframe.tilt_delay_s / dt));
  std::deque<Vec2> commanded(delay_steps, Vec2::Zero());
  // The position the autopilot's estimator reports lags the true one
  // (Airframe::position_lag_s): a ring of the past horizontal positions.
  std::vector<Vec2> past(static_cast<std::size_t>(std::lround(airframe.position_lag_s / dt)) + 1, pos.head<2>());
  std::size_t oldest = 0;
  const long sample_every = std::max(1, options.sample_every);
  long until_sample = sample_every;
  Vec3 estimate = pos;
  // Into a wind it cannot fly against, ArduCopter holds the target back to
  // the vehicle's progress for ever: a target's clock gaining under 1 s in
  // 120 s of flight ends the flight (a gale's plan took two minutes).
  constexpr double kStallClockS = 1, kStallWindowS = 120;
  double clock = 0, stall_mark_clock = 0, stall_mark_t = 0;
  for (long step = 1; t < options.max_time_s; ++step) {
    past[oldest] = pos.head<2>();
    if (++oldest == past.size()) oldest = 0;
    estimate << past[oldest], pos.z();
    // ArduCopter slows the target's clock when the vehicle falls behind it.
    double scale = 1;
    const double target_speed = target.velocity.norm();
    if (target_speed > 0) {
      const double inv_speed = 1 / target_speed;
      const Vec3 d = target.velocity * inv_speed;
      scale =
          std::clamp(0.05 + (vel.dot(d) - params.pos_xy_p * (target.position - estimate).dot(d)) * inv_speed, 0.0, 1.0);
    }
    track_scale += (scale - track_scale) * track_gain;
    target = nav.advance(track_scale * dt, estimate, t);
    clock += track_scale * dt;
    if (clock - stall_mark_clock >= kStallClockS)
      stall_mark_clock = clock, stall_mark_t = t;
    else if (t - stall_mark_t > kStallWindowS)
      break;  // not getting there: completed = false, as at max_time_s
    if (nav.done()) {
      // NAV_LAND: after a short leg to the land point, a descent at
      // LAND_SPEED reached within WPNAV_ACCEL_Z (it decides how close the
      // vehicle comes to the goal while it settles).
      if (t >= nav.reached_s().back() + params.land_delay_s) {
        land_rate = std::max(land_rate - limits.accel_z * dt, -params.land_speed_mps);
        land_drop += land_rate * dt;
      }
      target.position.z() += land_drop;
      target.velocity.z() = land_rate;
    }

    const Vec2 correction = position_p((target.position - estimate).head<2>());
    const Vec2 vel_error = target.velocity.head<2>() + correction - vel.head<2>();
    Vec2 accel_xy = target.accel.head<2>() + pid.update(vel_error, limit_vector);
    const Vec2 unlimited = accel_xy;
    const bool limited = limit_accel(target.velocity.head<2>(), accel_xy, tilt_limit);
    limit_vector = limited ? unlimited : Vec2::Zero();

    Vec2 applied = accel_xy;
    if (delay_steps > 0) {
      commanded.push_back(accel_xy);
      applied = commanded.front();
      commanded.pop_front();
    }
    const Vec2 lean = attitude.update(applied * (1 / kGravity));
    const double sec_tilt = std::sqrt(1 + lean.squaredNorm()), cos_tilt = 1 / sec_tilt;
    const Vec3 axis(lean.x() * cos_tilt, lean.y() * cos_tilt, cos_tilt);
    const double specific = vertical.update(target, pos.z(), vel.z(), accel_measured.z(), sec_tilt);
    const Vec3 air = vel - wind_here;
    // Air flowing in along the thrust axis takes thrust away (SIM_Motor).
    const double inflow = std::max(0.0, air.dot(axis));
    const double thrust_n = std::max(
        0.0, airframe.mass_kg * specific - 0.5 * airframe.air_density * airframe.inflow_area_m2 * inflow * inflow);
    if (step % kSlowSteps == 1) {
      wind_here = wind_at(pos.z());
      const Vec2& nose = heading.update(target.velocity.head<2>(), target.accel.head<2>(), 0.05 * limits.speed_xy);
      drag_accel = drag_force(airframe, air, axis, thrust_n, nose) * inv_mass;
    }
    Vec3 accel = axis * (thrust_n * inv_mass) + drag_accel;
    accel.z() -= kGravity;
    accel_measured = accel;
    const double speed2_before = speed2;
    vel += accel * dt;
    pos += vel * dt;
    t = static_cast<double>(step) * dt;
    speed2 = vel.squaredNorm();
    if (rest < 0) {
      if (limited) out.tilt_saturated = true;
      max_accel2 = std::max(max_accel2, accel_xy.squaredNorm());
      if (leave < 0 && speed2 >= rest2) {
        const double speed = std::sqrt(speed2), speed_before = std::sqrt(speed2_before);
        leave = t - dt * (speed - options.rest_speed_mps) / std::max(speed - speed_before, 1e-12);
      }
    }
    const bool sampled = --until_sample == 0;
    if (sampled) {
      until_sample = sample_every;
      raw.push_back({t, pos, vel, accel});
      if (options.target_track) options.target_track->push_back(target.position);
      if (options.targets) options.targets->push_back({t, target.position, target.velocity, target.accel});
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
    if (leave >= 0 && last_leg_flown && speed2 < rest2 && (pos - goal).norm() < rest_radius) {
      const double speed = std::sqrt(speed2), speed_before = std::sqrt(speed2_before);
      rest = speed2_before >= rest2 ? t - dt * (options.rest_speed_mps - speed) / std::max(speed_before - speed, 1e-12)
                                    : t;
      if (!sampled) raw.push_back({t, pos, vel, accel});
      rest_index = raw.size();
      if (!options.waypoint_times) break;
    }
  }
  out.max_tilt_deg = std::atan(std::sqrt(max_accel2) / kGravity) * 180 / std::numbers::pi;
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
  if (options.targets)
    for (FlownSample& s : *options.targets) s.t -= leave;
  if (options.waypoint_times) {
    // Each waypoint's closest approach, searched from the previous one's up
    // to the next one's reaching, the goal's up to 3 s past its own (the
    // corpus's windows).
    std::vector<FlownSample> all = out.samples;
    all.insert(all.end(), tail.begin(), tail.end());
    out.waypoint_times_s.push_back(0);
    std::size_t from = 0;
    // The vehicle flies its altitudes above where it armed, home_height above
    // the ground the file's altitudes are measured from: its closest
    // approach is to the waypoint that much lower in its own frame.
    const Vec3 lift(0, 0, airframe.home_height_m);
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
      out.waypoint_times_s.push_back(closest_time(all, from, last, mission.points[k] - lift, &at));
      from = at;
    }
  }
  return out;
}

}  // namespace uavplan::autopilot
