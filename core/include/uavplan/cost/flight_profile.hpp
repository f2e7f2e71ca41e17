#pragma once
// The flight profile of cost-model.md 4c: how a multirotor flies a polyline
// at commanded speeds (corner speeds, a_max ramps, climb and descent caps),
// and what that costs in the momentum model's power.
#include <algorithm>
#include <cmath>
#include <vector>

#include "uavplan/cost/momentum_power.hpp"
#include "uavplan/geometry/vec.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

/// What flying a path at its speeds takes.
struct FlightProfile {
  double energy_j = 0;
  double time_s = 0;
  bool within_limits = true;             ///< airspeed <= airspeed_max at both ends of every phase
  double max_airspeed_mps = 0;           ///< the largest of those airspeeds
  std::size_t max_airspeed_segment = 0;  ///< where it is (j of the path as given)
  std::vector<double> speeds_mps;        ///< per segment as given: V_j after the caps, 0 for a zero-length one
  std::vector<double> leg_time_s;        ///< per segment as given: the time its phases take
  std::vector<double> leg_energy_j;      ///< per segment as given: the energy of its phases
};

/// One phase (accelerate, cruise or decelerate) of one segment.
struct FlightPhase {
  std::size_t segment = 0;  ///< j of the path as given
  int accel = 0;            ///< +1 accelerate, 0 cruise, -1 decelerate
  double start_s = 0;       ///< time at its start
  double duration_s = 0;
  double speed_from = 0, speed_to = 0;  ///< ground speed along the segment at its ends
  double start_m = 0;                   ///< arc length along the segment at its start
  double length_m = 0;
  double energy_j = 0;
  Vec3 direction = Vec3::UnitX();
};

/// The profile's arithmetic (cost-model.md 4c), shared by the exact flight
/// and the optimiser's tabulated one.
namespace profile {

/// Speeds at the waypoints of the m flown segments `legs[0..m)` (each with
/// .speed, .length and unit .direction): at rest at both ends, a turn of 90
/// degrees or more stops the vehicle, then what a_max allows backward and
/// forward. `corner` has m + 1 entries.
template <class Legs>
void corner_speeds(const Legs& legs, std::size_t m, double a_max, double* corner) {
  corner[0] = corner[m] = 0;
  for (std::size_t j = 1; j < m; ++j)
    corner[j] =
        std::min(legs[j - 1].speed, legs[j].speed) * std::max(0.0, legs[j - 1].direction.dot(legs[j].direction));
  for (std::size_t j = m; j-- > 0;)
    corner[j] = std::min(corner[j], std::sqrt(corner[j + 1] * corner[j + 1] + 2 * a_max * legs[j].length));
  for (std::size_t j = 0; j < m; ++j)
    corner[j + 1] = std::min(corner[j + 1], std::sqrt(corner[j] * corner[j] + 2 * a_max * legs[j].length));
}

/// A segment's three phases from its corner speeds: the peak it reaches and
/// the lengths of its ramps up and down and of its cruise between.
struct Phases {
  double peak, up, down, cruise;
};
inline Phases segment_phases(double length, double speed, double c0, double c1, double a_max) {
  const double peak = std::min(speed, std::sqrt((2 * a_max * length + c0 * c0 + c1 * c1) / 2));
  const double up = (peak * peak - c0 * c0) / (2 * a_max), down = (peak * peak - c1 * c1) / (2 * a_max);
  return {peak, up, down, std::max(0.0, length - up - down)};  // rounding may leave a cruise below 0
}

}  // namespace profile

class MomentumFlight {
 public:
  /// Throws std::invalid_argument for an efficiency outside (0, 1].
  MomentumFlight(const mission::Vehicle& vehicle, const Vec3& wind);

  /// Flies p[0..n) at `speeds` (one per segment; nullptr: the cruise speed
  /// everywhere). `phases`, when given, receives every non-empty phase.
  FlightProfile fly(const Vec3* p, std::size_t n, const double* speeds,
                    std::vector<FlightPhase>* phases = nullptr) const;
  FlightProfile fly(const Path& path, const std::vector<double>& speeds = {},
                    std::vector<FlightPhase>* phases = nullptr) const {
    return fly(path.data(), path.size(), speeds.empty() ? nullptr : speeds.data(), phases);
  }

  /// V after the climb and descent caps along unit direction d.
  [[nodiscard]] double capped_speed(const Vec3& d, double speed) const;
  /// The largest ground speed along unit direction d whose airspeed stays
  /// within airspeed_max - margin (0 when even hovering there exceeds it).
  [[nodiscard]] double airspeed_limited_speed(const Vec3& d, double margin = 0) const;

  /// Energy of a ramp along d from speed s0 to s1 (8-point Gauss-Legendre).
  [[nodiscard]] double ramp_energy_j(const Vec3& d, double s0, double s1) const;
  /// Power cruising along d at speed s.
  [[nodiscard]] double cruise_power_w(const Vec3& d, double s) const { return power_.power_w(s * d, Vec3::Zero()); }

  [[nodiscard]] const MomentumPower& power() const { return power_; }
  [[nodiscard]] double accel_max() const { return a_max_; }
  [[nodiscard]] double cruise_speed() const { return cruise_; }
  [[nodiscard]] double climb_max() const { return climb_max_; }
  [[nodiscard]] double descent_max() const { return descent_max_; }
  [[nodiscard]] double airspeed_limit() const { return airspeed_max_; }

 private:
  MomentumPower power_;
  double cruise_, a_max_, climb_max_, descent_max_, airspeed_max_;
};

}  // namespace uavplan::cost
