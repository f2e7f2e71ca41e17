#include "uavplan/cost/flight_profile.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace uavplan::cost {

namespace {

// 8-point Gauss-Legendre on [-1, 1], as cost-model.md 4c lists them.
constexpr std::array<double, 8> kNodes{-0.9602898564975362, -0.7966664774136267, -0.5255324099163290,
                                       -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                       0.7966664774136267,  0.9602898564975362};
constexpr std::array<double, 8> kWeights{0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                         0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                         0.2223810344533745, 0.1012285362903763};

// A segment that is flown: the path's zero-length ones are dropped.
struct Leg {
  std::size_t segment;  // j of the path as given
  Vec3 direction;
  double length;
  double speed;  // V_j after the caps
};

}  // namespace

MomentumFlight::MomentumFlight(const mission::Vehicle& v, const Vec3& wind)
    : power_(v.energy.momentum, wind),
      cruise_(v.cruise_speed_mps),
      a_max_(v.accel_max_mps2),
      climb_max_(v.climb_max_mps),
      descent_max_(v.descent_max_mps),
      airspeed_max_(v.airspeed_max_mps) {}

double MomentumFlight::capped_speed(const Vec3& d, double speed) const {
  if (d.z() > 0) return std::min(speed, climb_max_ / d.z());
  if (d.z() < 0) return std::min(speed, descent_max_ / -d.z());
  return speed;
}

double MomentumFlight::airspeed_limited_speed(const Vec3& d, double margin) const {
  // |s d - w| = u_max: s^2 - 2 s (d.w) + |w|^2 - u_max^2 = 0, the larger root.
  const Vec3& w = power_.wind();
  const double dw = d.dot(w);
  const double u_max = std::max(0.0, airspeed_max_ - margin);
  const double disc = dw * dw - w.squaredNorm() + u_max * u_max;
  return disc < 0 ? 0.0 : std::max(0.0, dw + std::sqrt(disc));
}

double MomentumFlight::ramp_energy_j(const Vec3& d, double s0, double s1) const {
  if (s0 == s1) return 0;
  const double tau = std::abs(s1 - s0) / a_max_;
  const Vec3 a = (s1 > s0 ? a_max_ : -a_max_) * d;
  double sum = 0;
  for (std::size_t i = 0; i < kNodes.size(); ++i)
    sum += kWeights[i] * power_.power_w((s0 + (s1 - s0) * (1 + kNodes[i]) / 2) * d, a);
  return tau / 2 * sum;
}

FlightProfile MomentumFlight::fly(const Vec3* p, std::size_t n, const double* speeds,
                                  std::vector<FlightPhase>* phases) const {
  FlightProfile out;
  out.speeds_mps.assign(n > 1 ? n - 1 : 0, 0.0);
  out.leg_time_s.assign(out.speeds_mps.size(), 0.0);
  out.leg_energy_j.assign(out.speeds_mps.size(), 0.0);
  std::vector<Leg> legs;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const Vec3 delta = p[j + 1] - p[j];
    if (delta == Vec3::Zero()) continue;
    const double length = delta.norm();
    const Vec3 d = delta / length;
    const double speed = capped_speed(d, speeds ? speeds[j] : cruise_);
    legs.push_back({j, d, length, speed});
    out.speeds_mps[j] = speed;
  }
  const std::size_t m = legs.size();
  if (m == 0) return out;

  std::vector<double> corner(m + 1, 0.0);
  profile::corner_speeds(legs, m, a_max_, corner.data());

  const Vec3& wind = power_.wind();
  const auto note_airspeed = [&](const Vec3& d, double s, std::size_t segment) {
    const double airspeed = (s * d - wind).norm();
    if (airspeed > out.max_airspeed_mps) {
      out.max_airspeed_mps = airspeed;
      out.max_airspeed_segment = segment;
    }
  };
  for (std::size_t j = 0; j < m; ++j) {
    const Leg& leg = legs[j];
    const double c0 = corner[j], c1 = corner[j + 1];
    const auto [peak, up, down, cruise] = profile::segment_phases(leg.length, leg.speed, c0, c1, a_max_);
    const double e_up = ramp_energy_j(leg.direction, c0, peak);
    const double e_cruise = cruise > 0 ? cruise_power_w(leg.direction, peak) * cruise / peak : 0.0;
    const double e_down = ramp_energy_j(leg.direction, peak, c1);
    const double t_up = (peak - c0) / a_max_, t_cruise = cruise > 0 ? cruise / peak : 0.0,
                 t_down = (peak - c1) / a_max_;
    if (phases) {
      const auto add = [&](int accel, double t, double dt, double s0, double s1, double at, double len, double e) {
        if (dt > 0) phases->push_back({leg.segment, accel, t, dt, s0, s1, at, len, e, leg.direction});
      };
      add(+1, out.time_s, t_up, c0, peak, 0, up, e_up);
      add(0, out.time_s + t_up, t_cruise, peak, peak, up, cruise, e_cruise);
      add(-1, out.time_s + t_up + t_cruise, t_down, peak, c1, up + cruise, down, e_down);
    }
    out.energy_j += e_up + e_cruise + e_down;
    out.time_s += t_up + t_cruise + t_down;
    out.leg_energy_j[leg.segment] = e_up + e_cruise + e_down;
    out.leg_time_s[leg.segment] = t_up + t_cruise + t_down;
    for (double s : {c0, peak, c1}) note_airspeed(leg.direction, s, leg.segment);
  }
  out.within_limits = out.max_airspeed_mps <= airspeed_max_ + 1e-9;
  return out;
}

}  // namespace uavplan::cost
