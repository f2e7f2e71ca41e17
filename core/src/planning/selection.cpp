#include "uavplan/planning/selection.hpp"

#include <cmath>
#include <tuple>

namespace uavplan::planning {

std::size_t select_best(const std::vector<ScoredPath>& paths) {
  const auto key = [](const ScoredPath& p) {
    const double j = std::isnan(p.cost.J_total) ? INFINITY : p.cost.J_total;
    return std::tuple(!p.cost.flyable, !p.cost.feasible, j, p.island);  // a flyable path first
  };
  std::size_t best = 0;
  for (std::size_t i = 1; i < paths.size(); ++i)
    if (key(paths[i]) < key(paths[best])) best = i;
  return best;
}

}  // namespace uavplan::planning
