#pragma once
// An optimisation algorithm: a named factory of swarms (OMPL's Planner, pagmo's
// algorithm). Adding one is a new file and one line in registry.cpp.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "uavplan/optim/problem.hpp"
#include "uavplan/optim/swarm.hpp"

namespace uavplan::optim {

struct SwarmSettings {
  std::size_t particles = 100;
  int iterations = 100;  ///< planned total T (GEPSO's Eq. 20 uses it)
  std::uint64_t seed = 1;
  std::map<std::string, double> params;  ///< algorithm options by name
  /// Decision vectors to start from (e.g. reference routes): after
  /// initialisation they replace the swarm's worst members, whatever the
  /// algorithm. Empty: none.
  std::vector<std::vector<double>> seeds;
};

class Algorithm {
 public:
  virtual ~Algorithm() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// Creates and initialises (evaluates) a swarm. `problem` must outlive it.
  /// Throws std::invalid_argument on an unknown or out-of-range param.
  [[nodiscard]] virtual std::unique_ptr<Swarm> make_swarm(const Problem& problem,
                                                          const SwarmSettings& settings) const = 0;
  /// Throws std::invalid_argument when `params` holds an unknown or
  /// out-of-range option: what make_swarm would refuse, without a problem.
  virtual void check_params(const std::map<std::string, double>& params) const = 0;
};

}  // namespace uavplan::optim
