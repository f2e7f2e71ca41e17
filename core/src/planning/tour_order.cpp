#include "uavplan/planning/tour_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace uavplan::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t visit_count(const LegCostMatrix& cost) {
  if (cost.size() < 3) throw std::invalid_argument("tour order: expected a start, a goal and a point to visit");
  for (const auto& row : cost)
    if (row.size() != cost.size()) throw std::invalid_argument("tour order: the leg cost matrix is not square");
  return cost.size() - 2;
}

// Each of the nodes 1..n + 1 is entered once, by some leg from a node other
// than itself (and never from the goal): at least its cheapest one.
double entry_bound(const LegCostMatrix& cost) {
  const std::size_t goal = cost.size() - 1;
  double bound = 0;
  for (std::size_t j = 1; j <= goal; ++j) {
    double cheapest = kInf;
    for (std::size_t i = 0; i < goal; ++i)
      if (i != j) cheapest = std::min(cheapest, cost[i][j]);
    bound += cheapest;
  }
  return bound;
}

// Held-Karp: best[mask][k] is the least cost from the start through the
// visits in `mask`, ending at visit k (in mask).
TourOrder exact_order(const LegCostMatrix& cost, std::size_t n) {
  const std::size_t full = (std::size_t{1} << n) - 1;
  std::vector<std::vector<double>> best(full + 1, std::vector<double>(n, kInf));
  std::vector<std::vector<int>> from(full + 1, std::vector<int>(n, -1));
  for (std::size_t k = 0; k < n; ++k) best[std::size_t{1} << k][k] = cost[0][k + 1];
  for (std::size_t mask = 1; mask <= full; ++mask)
    for (std::size_t k = 0; k < n; ++k) {
      if (!(mask >> k & 1) || best[mask][k] == kInf) continue;
      for (std::size_t next = 0; next < n; ++next) {
        if (mask >> next & 1) continue;
        const std::size_t grown = mask | std::size_t{1} << next;
        const double c = best[mask][k] + cost[k + 1][next + 1];
        if (c < best[grown][next]) best[grown][next] = c, from[grown][next] = static_cast<int>(k);
      }
    }
  const std::size_t goal = n + 1;
  std::size_t last = 0;
  double total = kInf;
  for (std::size_t k = 0; k < n; ++k)
    if (const double c = best[full][k] + cost[k + 1][goal]; c < total) total = c, last = k;
  TourOrder out;
  out.cost = total;
  out.lower_bound = total;
  for (std::size_t mask = full, k = last; mask != 0;) {
    out.visits.push_back(k + 1);
    const int previous = from[mask][k];
    mask &= ~(std::size_t{1} << k);
    if (previous < 0) break;
    k = static_cast<std::size_t>(previous);
  }
  std::reverse(out.visits.begin(), out.visits.end());
  return out;
}

// Nearest neighbour, then moves that lower the cost until none does (each
// pass is O(n^2) moves of O(n) cost; bounded passes).
TourOrder heuristic_order(const LegCostMatrix& cost, std::size_t n) {
  std::vector<std::size_t> order;
  std::vector<bool> used(n + 1, false);
  for (std::size_t at = 0; order.size() < n;) {
    std::size_t pick = 0;
    double cheapest = kInf;
    for (std::size_t j = 1; j <= n; ++j)
      if (!used[j] && cost[at][j] < cheapest) cheapest = cost[at][j], pick = j;
    if (pick == 0)  // every remaining leg infinite: take them as listed
      for (std::size_t j = 1; j <= n && pick == 0; ++j)
        if (!used[j]) pick = j;
    used[pick] = true;
    order.push_back(pick);
    at = pick;
  }
  double best = tour_cost(cost, order);
  for (int pass = 0; pass < 50; ++pass) {
    bool improved = false;
    // Or-opt: move one visit elsewhere; 2-opt: reverse a stretch (the
    // matrix need not be symmetric, so every candidate is costed whole).
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        if (i == j) continue;
        std::vector<std::size_t> moved = order;
        const std::size_t v = moved[i];
        moved.erase(moved.begin() + static_cast<std::ptrdiff_t>(i));
        moved.insert(moved.begin() + static_cast<std::ptrdiff_t>(j), v);
        if (const double c = tour_cost(cost, moved); c < best - 1e-12)
          best = c, order = std::move(moved), improved = true;
        if (i < j) {
          std::vector<std::size_t> reversed = order;
          std::reverse(reversed.begin() + static_cast<std::ptrdiff_t>(i),
                       reversed.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          if (const double c = tour_cost(cost, reversed); c < best - 1e-12)
            best = c, order = std::move(reversed), improved = true;
        }
      }
    if (!improved) break;
  }
  return {order, best, false, std::min(best, entry_bound(cost))};
}

}  // namespace

double tour_cost(const LegCostMatrix& cost, const std::vector<std::size_t>& visits) {
  double total = 0;
  std::size_t at = 0;
  for (const std::size_t v : visits) total += cost[at][v], at = v;
  return total + cost[at][cost.size() - 1];
}

TourOrder given_order(const LegCostMatrix& cost) {
  const std::size_t n = visit_count(cost);
  TourOrder out;
  out.visits.resize(n);
  std::iota(out.visits.begin(), out.visits.end(), std::size_t{1});
  out.cost = tour_cost(cost, out.visits);
  out.exact = false;
  out.lower_bound = std::min(out.cost, entry_bound(cost));
  return out;
}

TourOrder best_order(const LegCostMatrix& cost) {
  const std::size_t n = visit_count(cost);
  return n <= kExactOrderMaxPoints ? exact_order(cost, n) : heuristic_order(cost, n);
}

}  // namespace uavplan::planning
