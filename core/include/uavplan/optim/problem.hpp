#pragma once
// What an optimiser minimises: a box-bounded function (pagmo's `problem`).
#include <cstddef>
#include <vector>

namespace uavplan::optim {

class Problem {
 public:
  virtual ~Problem() = default;
  [[nodiscard]] virtual std::size_t dimension() const = 0;
  [[nodiscard]] virtual const std::vector<double>& lower() const = 0;
  [[nodiscard]] virtual const std::vector<double>& upper() const = 0;
  /// Cost of a decision vector of `dimension()` values; +inf is allowed and
  /// is worse than every finite cost. Must be safe to call from several
  /// threads at once.
  [[nodiscard]] virtual double evaluate(const double* x) const = 0;
  /// A point the caller expects to be good (for a path: the straight line),
  /// for algorithms whose options ask to start around it. Empty: none.
  [[nodiscard]] virtual std::vector<double> initial_guess() const { return {}; }
};

/// A decision vector with its cost.
struct Candidate {
  std::vector<double> x;
  double cost = 0;
};

}  // namespace uavplan::optim
