#include "uavplan/planning/route_polish.hpp"

#include <algorithm>

#include "uavplan/planning/flight_repair.hpp"
#include "uavplan/planning/reference_routes.hpp"

namespace uavplan::planning {

namespace {

// Pulls each corner toward the middle of its neighbours (string pulling),
// in steps of 6 and 2 cm, where the flight stays flyable, keeps the
// floor and costs less: the route's corners lie outside the arcs, and
// ArduCopter's blends cut them by more or less than the floor needs.
ScoredPath pulled_taut(const cost::CostModel& cost, ScoredPath best, double floor_m) {
  for (const double step : {0.06, 0.02}) {
    for (std::size_t i = 1; i + 1 < best.path.size(); ++i) {
      Vec3 toward = 0.5 * (best.path[i - 1] + best.path[i + 1]) - best.path[i];
      toward.z() = 0;
      const double room = toward.norm();
      if (room < 1e-6) continue;
      Path p = best.path;
      p[i] += std::min(step, room) / room * toward;
      ScoredPath c = score_island_best(cost, best.island, std::move(p));
      if (c.cost.flyable && c.cost.min_clearance_m >= floor_m && c.cost.J_total < best.cost.J_total)
        best = std::move(c);
    }
  }
  return best;
}

bool asks_for_candidates(const mission::Mission& m) {
  const auto it = m.planner.params.find("route_candidates");
  return it != m.planner.params.end() && it->second != 0;
}

}  // namespace

std::vector<ScoredPath> route_candidates(const mission::Mission& mission, const cost::CostModel& cost, int island,
                                         double floor_m) {
  std::vector<ScoredPath> out;
  if (!asks_for_candidates(mission) || mission.world.obstacles.size() > kRouteCandidateTreeLimit) return out;
  // The flight is pushed out of trees wider by the floor: repair_clearance
  // in a world whose safety radius is r_safe + floor_m.
  mission::Mission kept = mission;
  kept.vehicle.safety_radius_m += floor_m;
  const cost::CostModel kept_cost(kept, cost.energy_weight());
  for (const double beyond : {floor_m, floor_m + 0.05, floor_m + 0.1, floor_m + 0.2}) {
    RouteOptions o;
    o.count = 1;
    o.margin_m = beyond;
    const auto routes = reference_routes(mission, o);
    if (routes.empty()) break;  // no wider route either
    ScoredPath s = score_island_best(kept_cost, island, routes.front().polyline);
    if (!s.cost.collision_free) s = repair_clearance(kept, kept_cost, std::move(s));
    ScoredPath real = score_island_best(cost, island, std::move(s.path));
    if (real.cost.flyable && real.cost.min_clearance_m >= floor_m) out.push_back(std::move(real));
  }
  if (out.empty()) return out;
  const auto best = std::min_element(
      out.begin(), out.end(), [](const ScoredPath& a, const ScoredPath& b) { return a.cost.J_total < b.cost.J_total; });
  *best = pulled_taut(cost, std::move(*best), floor_m);
  return out;
}

}  // namespace uavplan::planning
