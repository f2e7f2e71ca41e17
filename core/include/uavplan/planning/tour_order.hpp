#pragma once
// The order in which a mission visits its points (mission-file.md,
// `visit.order: best`): the order of least total leg cost, from node 0 (the
// start) through every visit node 1..n to node n + 1 (the goal, which is
// the start again for a round trip). Exact by dynamic programming over
// subsets (Held-Karp) up to kExactOrderMaxPoints; beyond, nearest neighbour
// improved by or-opt and 2-opt moves, with a lower bound to say how far
// from the optimum it may be.
#include <cstddef>
#include <vector>

namespace uavplan::planning {

/// Up to this many points the order is the exact best (2^n n^2 steps: 0.6
/// million at 12; mission-file.md asks exact up to 10).
inline constexpr std::size_t kExactOrderMaxPoints = 12;

/// cost[i][j]: the cost of the leg from node i to node j, (n + 2) x (n + 2).
using LegCostMatrix = std::vector<std::vector<double>>;

struct TourOrder {
  std::vector<std::size_t> visits;  ///< the visit nodes (1..n), in flying order
  double cost = 0;                  ///< the legs' costs summed, start to goal
  bool exact = true;                ///< the best order (else a heuristic's)
  /// No order costs less: each visit node and the goal are entered once,
  /// at least by their cheapest leg in. Equals `cost` when exact.
  double lower_bound = 0;
};

/// The tour's cost for `visits` in that order.
[[nodiscard]] double tour_cost(const LegCostMatrix& cost, const std::vector<std::size_t>& visits);

/// The visits as listed: 1, 2, ..., n.
[[nodiscard]] TourOrder given_order(const LegCostMatrix& cost);

/// The order of least total cost (exact up to kExactOrderMaxPoints points).
/// Throws std::invalid_argument for a matrix that is not square or has
/// fewer than 3 nodes.
[[nodiscard]] TourOrder best_order(const LegCostMatrix& cost);

}  // namespace uavplan::planning
