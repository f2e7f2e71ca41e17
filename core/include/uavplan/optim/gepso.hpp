#pragma once
// Generalized PSO (paper Eqs. 16, 18-20, Table 1; optimizers.md).
#include "uavplan/optim/algorithm.hpp"

namespace uavplan::optim {

struct GepsoParams {
  double omega1 = 0.5, omega2 = 0.5, omega3 = 0.8, omega4 = 0.8, omega5 = 0.9;
  double alpha1 = 4.5, alpha2 = 2.0, alpha3 = 2.0;
  double phi1 = 2.0, phi2 = 2.5, phi3 = 2.0, phi4 = 2.5;
  double gamma = 0.9;
  double omega_min = 0.4, omega_max = 0.9;

  // Extensions beyond the paper (optimizers.md); the defaults are the paper's.
  double init_line = 0;     ///< > 0: start within +-init_line of the box around the problem's guess
  double vrand_decay = 0;   ///< 1: scale the v_rand term by (1 - t/T), so the swarm settles
  double refine_evals = 0;  ///< > 0: compass search on the final best with this many evaluations
  double vrand_peer = 0;    ///< 1: the peer reading of v_rand (optimizers.md): another particle's velocity at t-1

  /// Eq. 19: psi = 2 / |2 - (phi2 - phi3)^2 - 5 (phi2 + phi3)|.
  [[nodiscard]] double psi() const;
  /// Table 1 with any of `overrides` (by field name); throws on unknown keys.
  static GepsoParams from(const std::map<std::string, double>& overrides);
};

class Gepso final : public Algorithm {
 public:
  [[nodiscard]] std::string name() const override { return "gepso"; }
  [[nodiscard]] std::unique_ptr<Swarm> make_swarm(const Problem& problem, const SwarmSettings& settings) const override;
  void check_params(const std::map<std::string, double>& params) const override;
};

}  // namespace uavplan::optim
