#include "uavplan/planning/selection.hpp"

#include <cmath>
#include <tuple>

#include "uavplan/planning/flight_repair.hpp"
#include "uavplan/planning/speed_choice.hpp"
#include "uavplan/planning/waypoint_acceptance.hpp"

namespace uavplan::planning {

ScoredPath score_island_best(const cost::CostModel& cost, int island, Path path) {
  ScoredPath s;
  s.island = island;
  s.speeds = planned_speeds(cost, path);
  s.cost = cost.breakdown(path, s.speeds);
  s.path = std::move(path);
  return s;
}

ScoredPath as_flown(const mission::Mission& mission, const cost::CostModel& cost, const ScoredPath& s) {
  std::vector<ScoredPath> ways;
  for (const KeepWaypoint keep : {KeepWaypoint::earlier, KeepWaypoint::later}) {
    auto accepted = merge_within_acceptance(s.path, mission.vehicle.acceptance_radius_m, keep);
    if (accepted.merged == 0) return s;
    ways.push_back(score_island_best(cost, s.island, std::move(accepted.path)));
    ways.back().merged_waypoints = accepted.merged;
  }
  return ways[select_best(ways)];
}

ScoredPath finish_plan(const mission::Mission& mission, const cost::CostModel& cost,
                       const std::vector<ScoredPath>& islands) {
  std::vector<ScoredPath> flown;
  flown.reserve(islands.size());
  for (const auto& s : islands) flown.push_back(as_flown(mission, cost, s));
  ScoredPath best = repair_for_flight(mission, cost, flown[select_best(flown)]);
  if (!best.speeds.empty()) {
    best.speeds = optimise_speeds(cost, best.path, best.speeds);
    best.cost = cost.breakdown(best.path, best.speeds);
  }
  return best;
}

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
