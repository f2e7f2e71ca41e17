#pragma once
// The momentum model's power, tabulated for the optimiser's inner loop.
//
// Flying a segment costs a cruise power and two ramp integrals, each of
// which the exact model gets from an iterative inflow solve at 17 speeds.
// Two tables replace them:
// - Cruise: with no acceleration the power depends on the airspeed vector u
//   alone, and only through its horizontal and vertical parts (gravity is
//   the one fixed direction), so P_cruise = Q(|u_h|, u_z) for any wind.
//   Cubic Hermite in |u_h| (with the exact slope), linear in u_z, which the
//   climb and descent caps keep within [-descent_max, climb_max].
// - Ramps: along a unit direction d the power at speed s and acceleration
//   +-a d depends on s, d_z and (in wind) the angle psi between d's
//   horizontal part and the wind. On a grid of (d_z, cos psi) the tables
//   hold H_+-(s) = int_0^s P(sigma d, +-a d) dsigma, so a ramp from s0 to s1
//   costs |H(s1) - H(s0)| / a: cubic Hermite in s (the slope is the power
//   itself), bilinear across directions.
// Measured against the exact model in the tests.
#include <cstddef>
#include <memory>
#include <vector>

#include "uavplan/cost/flight_profile.hpp"

namespace uavplan::cost {

class PowerTable {
 public:
  /// Speeds up to `max_speed`; `speed_range`, when set, for best_speed().
  PowerTable(const MomentumFlight& flight, double max_speed, const mission::SpeedRange* speed_range);

  /// A direction's place in the ramp grid, computed once per segment.
  struct Direction {
    Vec3 d;
    std::size_t cell[4];  ///< the four (or two, in calm air) grid nodes around it
    double weight[4];
    int count;
  };
  [[nodiscard]] Direction locate(const Vec3& d) const;

  [[nodiscard]] double cruise_power_w(const Direction& d, double s) const { return cruise_power_w(s * d.d); }
  /// The same at ground velocity v (any direction; no locate() needed).
  [[nodiscard]] double cruise_power_w(const Vec3& v) const;
  /// The same at an airspeed of horizontal part `horizontal` (>= 0) and
  /// vertical part `vertical`.
  [[nodiscard]] double airspeed_power_w(double horizontal, double vertical) const;
  [[nodiscard]] const Vec3& wind() const { return wind_; }
  /// Energy of a ramp from s0 to s1 (either way).
  [[nodiscard]] double ramp_energy_j(const Direction& d, double s0, double s1) const;
  /// The cruise speed of least energy per metre in the speed range.
  [[nodiscard]] double best_speed(const Direction& d) const;

  /// One table per vehicle, wind and speed limit in this process (a small
  /// cache: building one takes milliseconds in calm air, tens in wind).
  static std::shared_ptr<const PowerTable> shared(const mission::Vehicle& vehicle, const Vec3& wind, double max_speed);

 private:
  void build_cruise(const MomentumFlight& flight, double max_speed);
  void build_ramps(const MomentumFlight& flight, double max_speed, const mission::SpeedRange* range);
  [[nodiscard]] double ramp_integral(const Direction& d, int table, double s) const;

  double a_max_;
  Vec3 wind_;
  // Cruise: Q over |u_h| (rows) and u_z (columns).
  double horizontal_step_, vertical_step_, vertical_min_;
  std::size_t horizontal_nodes_, vertical_nodes_;
  std::vector<double> cruise_, cruise_slope_;
  // Ramps: per direction node, table 0 accelerating, 1 decelerating, per speed.
  double speed_step_;
  std::size_t speeds_, dz_nodes_, heading_nodes_;
  Vec3 wind_unit_;  // horizontal, zero in calm air
  std::vector<double> ramp_power_, ramp_integral_, best_;
  [[nodiscard]] std::size_t ramp_index(std::size_t node, int table, std::size_t k) const {
    return (node * 2 + static_cast<std::size_t>(table)) * speeds_ + k;
  }
};

}  // namespace uavplan::cost
