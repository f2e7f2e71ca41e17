#include "uavplan/optim/compass_search.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan::optim {

Candidate compass_search(const Problem& problem, Candidate start, std::size_t budget, std::size_t& used) {
  const auto& lb = problem.lower();
  const auto& ub = problem.upper();
  const std::size_t dim = problem.dimension();
  double fraction = 0.02;  // initial step: 2 % of each dimension's range
  Candidate best = std::move(start);
  std::vector<double> trial = best.x;
  std::size_t spent = 0;
  while (spent < budget && fraction > 1e-6) {
    bool improved = false;
    for (std::size_t d = 0; d < dim && spent < budget; ++d) {
      const double step = fraction * (ub[d] - lb[d]);
      for (const double sign : {1.0, -1.0}) {
        if (spent >= budget) break;
        trial[d] = std::clamp(best.x[d] + sign * step, lb[d], ub[d]);
        if (trial[d] == best.x[d]) continue;
        const double f = problem.evaluate(trial.data());
        ++spent;
        if (f < best.cost) {
          best.x[d] = trial[d];
          best.cost = f;
          improved = true;
          break;
        }
        trial[d] = best.x[d];
      }
    }
    if (!improved) fraction /= 2;
  }
  used += spent;
  return best;
}

}  // namespace uavplan::optim
