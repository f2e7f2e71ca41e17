#include "uavplan/cost/takeoff_landing.hpp"

#include <algorithm>
#include <cmath>

#include "uavplan/cost/held_flight.hpp"

namespace uavplan::cost {

namespace {
// A vertical move of `h` metres from rest to rest at most `v` m/s with
// acceleration `a`: a trapezoid, or a triangle when it is short.
double vertical_time_s(double h, double v, double a) {
  if (!(h > 0) || !(v > 0) || !(a > 0)) return 0;
  return h < v * v / a ? 2 * std::sqrt(h / a) : h / v + v / a;
}
// ArduCopter's LAND at its defaults: LAND_SPEED 50 cm/s below LAND_ALT_LOW
// (10 m), WPNAV_SPEED_DN above it.
constexpr double kLandSpeedMps = 0.5;
constexpr double kLandAltLowM = 10;
}  // namespace

TakeoffLanding takeoff_landing(const mission::Mission& m, const EnergyModel& energy, const Vec3& from, const Vec3& to) {
  const auto agl = [&](const Vec3& p) { return p.z() - m.world.terrain.height_at(p.x(), p.y()); };
  const bool arducopter = m.vehicle.autopilot == mission::Autopilot::arducopter;
  const double a_z = arducopter ? m.vehicle.accel_z_max_mps2 : m.vehicle.accel_max_mps2;
  TakeoffLanding out;
  out.takeoff_s = vertical_time_s(agl(from), m.vehicle.climb_max_mps, a_z);
  const double landing_h = std::max(0.0, agl(to)), high = std::max(0.0, landing_h - kLandAltLowM);
  out.landing_s =
      vertical_time_s(high, m.vehicle.descent_max_mps, a_z) + std::min(landing_h, kLandAltLowM) / kLandSpeedMps;
  out.energy_j = hover_power_w(m, energy) * (out.takeoff_s + out.landing_s);
  return out;
}

TakeoffLanding takeoff_landing(const mission::Mission& m, const EnergyModel& energy) {
  return takeoff_landing(m, energy, m.start, m.goal);
}

}  // namespace uavplan::cost
