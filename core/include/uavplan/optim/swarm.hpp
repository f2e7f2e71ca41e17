#pragma once
// One running population of an algorithm (pagmo's population + algorithm
// state): advanced one iteration at a time so that an island can migrate
// between iterations and a caller can cancel between them.
#include <cstddef>
#include <vector>

#include "uavplan/optim/problem.hpp"

namespace uavplan::optim {

class Swarm {
 public:
  virtual ~Swarm() = default;

  /// One iteration: every particle (learner) updated once.
  virtual void iterate() = 0;

  /// Global best so far.
  [[nodiscard]] virtual const Candidate& best() const = 0;

  /// The `count` best members (positions in the problem's space), best first.
  [[nodiscard]] virtual std::vector<Candidate> best_members(std::size_t count) const = 0;

  /// Replaces the worst members (positions and personal bests) with `incoming`.
  virtual void replace_worst(const std::vector<Candidate>& incoming) = 0;

  /// Cost evaluations so far, initialisation included.
  [[nodiscard]] virtual std::size_t evaluations() const = 0;
};

}  // namespace uavplan::optim
