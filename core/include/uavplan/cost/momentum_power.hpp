#pragma once
// Electrical power of a multirotor from momentum theory with the thrust
// vector (cost-model.md 4c; Stolaroff et al. 2018): the rotor axis follows
// the thrust that carries the weight, the drag and the inertia, and the
// induced velocity comes from Glauert's inflow equation.
#include "uavplan/geometry/vec.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

class MomentumPower {
 public:
  /// `wind`: the air's ENU velocity. Throws std::invalid_argument when the
  /// efficiency (given or derived from the hover power) is outside (0, 1].
  MomentumPower(const mission::MomentumParams& params, const Vec3& wind);

  /// P(v, a) in watts for ground velocity v and acceleration a (ENU).
  [[nodiscard]] double power_w(const Vec3& velocity, const Vec3& acceleration) const;

  /// eta, as given or derived from hover_power_w.
  [[nodiscard]] double efficiency() const { return eta_; }
  /// Shaft power in still air at rest: kappa m g v_h + P_0.
  [[nodiscard]] double hover_shaft_power_w() const;
  [[nodiscard]] const Vec3& wind() const { return wind_; }

  /// The largest root on (0, inf) of v sqrt(u_p^2 + (u_t + v)^2) = v_h^2,
  /// to full double precision (exposed for tests).
  [[nodiscard]] static double induced_velocity(double u_t, double u_p, double v_h_squared);

 private:
  mission::MomentumParams p_;
  Vec3 wind_;
  double disk_area_;   ///< n pi R^2
  double half_rho_s_;  ///< 0.5 rho S_FP
  double eta_;
};

/// eta for `params`: `efficiency` when given, else P_s(hover) / (hover_power_w - P_av).
double momentum_efficiency(const mission::MomentumParams& params);

}  // namespace uavplan::cost
