#pragma once
// Teaching-learning-based optimisation (Rao, Savsani and Vakharia 2011).
#include "uavplan/optim/algorithm.hpp"

namespace uavplan::optim {

class Tlbo final : public Algorithm {
 public:
  [[nodiscard]] std::string name() const override { return "tlbo"; }
  [[nodiscard]] std::unique_ptr<Swarm> make_swarm(const Problem& problem, const SwarmSettings& settings) const override;
  void check_params(const std::map<std::string, double>& params) const override;
};

}  // namespace uavplan::optim
