#pragma once
// Which island's path is the result: the same rule in one process and in the
// energy estimator, so that both give the same answer.
#include <vector>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/geometry/vec.hpp"

namespace uavplan::planning {

struct ScoredPath {
  int island = 0;
  Path path;
  cost::CostBreakdown cost;
};

/// Index of the best: feasible before infeasible, then the lowest J_total
/// (+inf last), then the lowest island index. `paths` must not be empty.
std::size_t select_best(const std::vector<ScoredPath>& paths);

}  // namespace uavplan::planning
