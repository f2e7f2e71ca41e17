#pragma once
// Standard PSO (paper Eqs. 16-17) and angle-encoded theta-PSO (Zhong, Li and
// Qian 2008), as optimizers.md gives them.
#include "uavplan/optim/algorithm.hpp"

namespace uavplan::optim {

class Pso final : public Algorithm {
 public:
  [[nodiscard]] std::string name() const override { return "pso"; }
  [[nodiscard]] std::unique_ptr<Swarm> make_swarm(const Problem& problem, const SwarmSettings& settings) const override;
  void check_params(const std::map<std::string, double>& params) const override;
};

class ThetaPso final : public Algorithm {
 public:
  [[nodiscard]] std::string name() const override { return "theta-pso"; }
  [[nodiscard]] std::unique_ptr<Swarm> make_swarm(const Problem& problem, const SwarmSettings& settings) const override;
  void check_params(const std::map<std::string, double>& params) const override;
};

}  // namespace uavplan::optim
