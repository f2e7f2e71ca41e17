#include "uavplan/cost/arducopter_model.hpp"

#include <algorithm>
#include <cmath>

#include "uavplan/io/speed_commands.hpp"

namespace uavplan::cost {

namespace {

// How close the decimated track stays to the flight.
constexpr double kTrackToleranceM = 0.002;

// Douglas-Peucker: the points of `p` within `tolerance` of the polyline.
std::vector<std::size_t> decimate(const std::vector<Vec3>& p, double tolerance) {
  const std::size_t n = p.size();
  if (n < 3) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    const Vec3 d = p[b] - p[a];
    const double dd = d.squaredNorm();
    double worst = 0;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double f = dd > 0 ? std::clamp((p[i] - p[a]).dot(d) / dd, 0.0, 1.0) : 0.0;
      const double e = (p[a] + f * d - p[i]).squaredNorm();
      if (e > worst) {
        worst = e;
        at = i;
      }
    }
    if (worst > tolerance * tolerance) {
      keep[at] = true;
      stack.push_back({a, at});
      stack.push_back({at, b});
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(i);
  return out;
}

// The integral of f over [0, end] from samples at times t (sorted),
// Simpson's rule on the evenly spaced run, trapezoids at its two ends.
double integrate(const std::vector<double>& t, const std::vector<double>& f, double end) {
  const std::size_t n = t.size();
  if (n < 2 || !(end > 0)) return 0;
  auto value_at = [&](double x) {
    const auto it = std::upper_bound(t.begin(), t.end(), x);
    const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - t.begin()), 1, n - 1);
    const double w = t[i] > t[i - 1] ? std::clamp((x - t[i - 1]) / (t[i] - t[i - 1]), 0.0, 1.0) : 0.0;
    return f[i - 1] + w * (f[i] - f[i - 1]);
  };
  std::size_t first = 0;
  while (first < n && t[first] < 0) ++first;
  std::size_t last = first;
  while (last + 1 < n && t[last + 1] <= end) ++last;
  if (first >= n || t[first] > end) return end * 0.5 * (value_at(0) + value_at(end));
  double sum = 0.5 * t[first] * (value_at(0) + f[first]) + 0.5 * (end - t[last]) * (f[last] + value_at(end));
  std::size_t i = first;
  for (; i + 2 <= last; i += 2) sum += (t[i + 2] - t[i]) / 6 * (f[i] + 4 * f[i + 1] + f[i + 2]);
  if (i < last) sum += 0.5 * (t[last] - t[i]) * (f[i] + f[last]);
  return sum;
}

}  // namespace

autopilot::ArduCopterParams arducopter_params(const mission::Vehicle& v) {
  autopilot::ArduCopterParams p;
  p.nav.speed_xy = v.cruise_speed_mps;
  p.nav.speed_up = v.climb_max_mps;
  p.nav.speed_down = v.descent_max_mps;
  p.nav.accel_xy = v.accel_max_mps2;
  p.nav.accel_z = v.accel_z_max_mps2;
  p.nav.accel_corner = v.corner_accel_mps2();
  p.nav.jerk = v.jerk_max_mps3;
  p.nav.wp_radius = std::max(0.05, v.wp_radius_m);  // ArduCopter's least WPNAV_RADIUS
  p.angle_max_deg = v.tilt_max_deg;
  return p;
}

autopilot::Airframe airframe(const mission::Vehicle& v) {
  autopilot::Airframe a;
  a.mass_kg = v.energy.momentum.mass_kg;
  a.drag_area_m2 = v.energy.momentum.drag_area_m2;
  a.air_density = v.energy.momentum.air_density;
  return a;
}

ArduCopterModel::ArduCopterModel(const mission::Mission& mission)
    : params_(arducopter_params(mission.vehicle)),
      airframe_(airframe(mission.vehicle)),
      power_(mission.vehicle.energy.momentum, mission.wind.velocity()),
      frame_(mission.geo),
      map_(mission.geo, mission.start),
      home_ground_(mission.world.terrain.height_at(mission.start.x(), mission.start.y())),
      wind_(mission.wind.velocity()) {
  const Vec3 origin = map_.to_enu(Vec3::Zero());
  to_enu_scale_ = {(map_.to_enu(Vec3::UnitX()) - origin).head<2>().norm(),
                   (map_.to_enu(Vec3::UnitY()) - origin).head<2>().norm()};
}

autopilot::WaypointMission ArduCopterModel::waypoint_mission(const Path& path, const std::vector<double>& capped,
                                                             const std::vector<double>& holds_s) const {
  autopilot::WaypointMission wm;
  wm.points.reserve(path.size());
  for (const Vec3& p : path) {
    Vec3 ap = map_.to_autopilot(p);
    ap.z() = p.z() - home_ground_;  // the file's altitudes are relative to home, on the ground at the start
    wm.points.push_back(ap);
  }
  wm.speed_commands = io::speed_commands(path, capped);
  wm.holds_s.assign(path.size() > 1 ? path.size() - 1 : 0, 0.0);
  // Leg k ends at point k + 1: its hold is that point's.
  for (std::size_t k = 0; k < wm.holds_s.size() && k + 1 < holds_s.size(); ++k) wm.holds_s[k] = holds_s[k + 1];
  return wm;
}

FlownPath ArduCopterModel::fly(const Path& path, const std::vector<double>& capped, int samples_per_segment,
                               const std::vector<double>& holds_s) const {
  FlownPath out;
  if (path.size() < 2) {
    if (!path.empty())
      out.track = {path.front()}, out.track_t = {0}, out.track_segment = {0}, out.monitoring = {path.front()},
      out.waypoint_times_s = {0};
    return out;
  }
  const Vec3 wind_ap(wind_.x() / to_enu_scale_.x(), wind_.y() / to_enu_scale_.y(), wind_.z());
  const autopilot::FlownTrajectory flight =
      autopilot::fly(waypoint_mission(path, capped, holds_s), params_, airframe_, wind_ap);
  out.completed = flight.completed;
  out.tilt_limited = flight.tilt_saturated;
  out.duration_s = flight.duration_s;
  out.waypoint_times_s = flight.waypoint_times_s;
  for (double& w : out.waypoint_times_s) w = std::clamp(w, 0.0, out.duration_s);

  const std::size_t n = flight.samples.size();
  std::vector<Vec3> enu(n);
  std::vector<double> t(n), watts(n);
  for (std::size_t i = 0; i < n; ++i) {
    const autopilot::FlownSample& s = flight.samples[i];
    enu[i] = map_.to_enu(s.position);
    enu[i].z() = s.position.z() + home_ground_ + airframe_.home_height_m;
    const Vec3 v(s.velocity.x() * to_enu_scale_.x(), s.velocity.y() * to_enu_scale_.y(), s.velocity.z());
    const Vec3 a(s.accel.x() * to_enu_scale_.x(), s.accel.y() * to_enu_scale_.y(), s.accel.z());
    t[i] = s.t;
    watts[i] = power_.power_w(v, a);
    if (s.t >= 0 && s.t <= out.duration_s) out.max_airspeed_mps = std::max(out.max_airspeed_mps, (v - wind_).norm());
  }
  out.energy_j = integrate(t, watts, out.duration_s);
  for (std::size_t i = 0; i < n; ++i)
    if (t[i] >= 0 && t[i] <= out.duration_s) out.power_t.push_back(t[i]), out.power_w.push_back(watts[i]);

  // The track within [0, duration], ends interpolated.
  auto at_time = [&](double x) {
    const auto it = std::upper_bound(t.begin(), t.end(), x);
    const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - t.begin()), 1, n - 1);
    const double w = t[i] > t[i - 1] ? std::clamp((x - t[i - 1]) / (t[i] - t[i - 1]), 0.0, 1.0) : 0.0;
    return Vec3(enu[i - 1] + w * (enu[i] - enu[i - 1]));
  };
  std::vector<Vec3> flown{at_time(0)};
  std::vector<double> flown_t{0};
  for (std::size_t i = 0; i < n; ++i)
    if (t[i] > 0 && t[i] < out.duration_s) {
      flown.push_back(enu[i]);
      flown_t.push_back(t[i]);
    }
  flown.push_back(at_time(out.duration_s));
  flown_t.push_back(out.duration_s);
  for (std::size_t i : decimate(flown, kTrackToleranceM)) {
    out.track.push_back(flown[i]);
    out.track_t.push_back(flown_t[i]);
  }
  for (std::size_t i = 0; i + 1 < out.track.size(); ++i) out.length_m += (out.track[i + 1] - out.track[i]).norm();

  const std::size_t segments = path.size() - 1;
  std::size_t j = 0;
  for (double x : out.track_t) {
    while (j + 1 < segments && x >= out.waypoint_times_s[j + 1]) ++j;
    out.track_segment.push_back(j);
  }
  out.segment_peak_mps.assign(segments, 0.0);
  for (std::size_t i = 0, k = 0; i < n; ++i) {
    if (t[i] < 0 || t[i] > out.duration_s) continue;
    while (k + 1 < segments && t[i] >= out.waypoint_times_s[k + 1]) ++k;
    const autopilot::FlownSample& sample = flight.samples[i];
    const Vec3 v(sample.velocity.x() * to_enu_scale_.x(), sample.velocity.y() * to_enu_scale_.y(), sample.velocity.z());
    out.segment_peak_mps[k] = std::max(out.segment_peak_mps[k], v.norm());
  }
  const int s = std::max(1, samples_per_segment);
  for (std::size_t k = 0; k < segments; ++k) {
    const double t0 = out.waypoint_times_s[k], t1 = std::max(t0, out.waypoint_times_s[k + 1]);
    for (int i = 0; i < s; ++i) out.monitoring.push_back(at_time(t0 + (t1 - t0) * i / s));
  }
  out.monitoring.push_back(at_time(out.duration_s));
  return out;
}

}  // namespace uavplan::cost
