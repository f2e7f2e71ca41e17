#include "uavplan/cost/momentum_power.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace uavplan::cost {

namespace {

double disk_area(const mission::MomentumParams& p) {
  return p.rotors * std::numbers::pi * p.rotor_radius_m * p.rotor_radius_m;
}

// Shaft power in still air at rest (u = 0, a = 0, T = m g): there v_i = v_h.
double hover_shaft_power(const mission::MomentumParams& p) {
  const double thrust = p.mass_kg * mission::limits::kGravityMps2;
  const double v_h = std::sqrt(thrust / (2 * p.air_density * disk_area(p)));
  return p.induced_factor * thrust * v_h + p.profile_power_w;
}

// f(v) = v sqrt(u_p^2 + (u_t + v)^2) - v_h^2.
struct Inflow {
  double u_t, u_p, v_h2;
  // sqrt, not std::hypot: this is the inner loop, and nothing here is near overflow.
  [[nodiscard]] double f(double v) const { return v * std::sqrt(u_p * u_p + (u_t + v) * (u_t + v)) - v_h2; }
};

// The largest root of an increasing f on [lo, hi] with f(lo) < 0 <= f(hi),
// halved until the interval cannot shrink (full precision).
double bisect(const Inflow& in, double lo, double hi) {
  for (int i = 0; i < 2100; ++i) {  // 2100 halvings reach any double from any double
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (in.f(mid) < 0 ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

double momentum_efficiency(const mission::MomentumParams& p) {
  if (p.efficiency) return *p.efficiency;
  return hover_shaft_power(p) / (p.hover_power_w - p.avionics_w);
}

MomentumPower::MomentumPower(const mission::MomentumParams& params, const Vec3& wind)
    : p_(params),
      wind_(wind),
      disk_area_(disk_area(params)),
      half_rho_s_(0.5 * params.air_density * params.drag_area_m2),
      eta_(momentum_efficiency(params)) {
  if (!(eta_ > 0 && eta_ <= 1))
    throw std::invalid_argument("the rotor efficiency eta = " + std::to_string(eta_) + " is outside (0, 1]: " +
                                (params.efficiency ? std::string("check vehicle.energy.efficiency")
                                                   : "vehicle.energy.hover_power_w is too low for this vehicle (hover "
                                                     "shaft power " +
                                                         std::to_string(hover_shaft_power(params)) + " W)"));
}

double MomentumPower::hover_shaft_power_w() const { return hover_shaft_power(p_); }

double MomentumPower::induced_velocity(double u_t, double u_p, double v_h2) {
  const Inflow in{u_t, u_p, v_h2};
  const double b = std::max(0.0, -u_t);
  if (in.f(b) <= 0) {
    // f is increasing and convex on [b, inf) and f(v_h + b) >= 0: Newton
    // from there falls to the root monotonically; it has converged when a
    // step no longer goes down. Since sqrt(u_p^2 + (u_t + v)^2) is at least
    // u_p and at least u_t + v, v_h^2 / u_p and the root of v (u_t + v) =
    // v_h^2 are upper bounds too (past the root, in the convex part): start
    // from the least of them, a few steps fewer.
    double v = std::sqrt(v_h2) + b;
    v = std::min(v, 0.5 * (std::sqrt(u_t * u_t + 4 * v_h2) - u_t));
    if (u_p > 0) v = std::min(v, v_h2 / u_p);
    v = std::max(v, b);
    for (int i = 0; i < 200; ++i) {
      const double s = std::sqrt(u_p * u_p + (u_t + v) * (u_t + v));
      const double slope = s + v * (u_t + v) / s;
      const double next = v - (v * s - v_h2) / slope;
      if (!(next < v)) break;
      v = next;
    }
    return v;
  }
  // Windmill state (-u_t u_p > v_h^2): the root lies below c = -u_t, where
  // f may rise, fall and rise again. f' has the sign of 2v^2 - 3cv + c^2 +
  // u_p^2: with no real zero f increases on [0, c]; else it falls on
  // [v1, v2] and the largest root is past v2 when f(v2) < 0, before v1 otherwise.
  const double c = -u_t;
  const double disc = c * c - 8 * u_p * u_p;
  if (disc <= 0) return bisect(in, 0, c);
  const double root = std::sqrt(disc);
  const double v1 = 0.25 * (3 * c - root), v2 = 0.25 * (3 * c + root);
  return in.f(v2) < 0 ? bisect(in, v2, c) : bisect(in, 0, v1);
}

double MomentumPower::power_w(const Vec3& velocity, const Vec3& acceleration) const {
  const Vec3 u = velocity - wind_;
  const double airspeed = u.norm();
  Vec3 force = p_.mass_kg * acceleration + half_rho_s_ * airspeed * u;
  force.z() += p_.mass_kg * mission::limits::kGravityMps2;
  const double thrust = force.norm();
  const Vec3 axis = thrust > 0 ? Vec3(force / thrust) : Vec3::UnitZ();
  const double u_t = u.dot(axis);
  const double u_p = (u - u_t * axis).norm();
  const double v_h2 = thrust / (2 * p_.air_density * disk_area_);
  const double v_i = induced_velocity(u_t, u_p, v_h2);
  const double ratio = u_p / p_.tip_speed_mps;
  const double shaft = thrust * (u_t + p_.induced_factor * v_i) + p_.profile_power_w * (1 + 3 * ratio * ratio);
  return std::max(shaft, p_.profile_power_w) / eta_ + p_.avionics_w;
}

}  // namespace uavplan::cost
