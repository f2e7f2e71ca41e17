#include "uavplan/planning/route_polish.hpp"

#include "uavplan/planning/flight_repair.hpp"
#include "uavplan/planning/reference_routes.hpp"

namespace uavplan::planning {

namespace {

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
  for (const double beyond : {floor_m, floor_m + 0.1, floor_m + 0.2}) {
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
  return out;
}

}  // namespace uavplan::planning
