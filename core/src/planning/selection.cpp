#include "uavplan/planning/selection.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "uavplan/planning/flight_repair.hpp"
#include "uavplan/planning/planning_margin.hpp"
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

ScoredPath drop_needless_waypoints(const mission::Mission& mission, const cost::CostModel& cost, ScoredPath best) {
  const auto it = mission.planner.params.find("prune_waypoints");
  if (it == mission.planner.params.end() || it->second == 0 || !best.cost.flyable) return best;
  // Never closer to the trees than the path is, or than the margin asked for where the path keeps more.
  const double floor_m = std::min(best.cost.min_clearance_m, planning_margin_m(mission));
  for (std::size_t round = 0; best.path.size() > 2 && round < kMaxPrunedWaypoints; ++round) {
    // The removals the optimiser's own objective says are cheaper, cheapest first; the first that
    // passes every check, with as much room, in the full flight model is taken.
    std::vector<std::pair<double, std::size_t>> cheaper;
    const double now = cost.objective(best.path.data(), best.path.size());
    for (std::size_t i = 1; i + 1 < best.path.size(); ++i) {
      Path p = best.path;
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
      if (const double j = cost.objective(p.data(), p.size()); j < now) cheaper.emplace_back(j, i);
    }
    std::sort(cheaper.begin(), cheaper.end());
    bool dropped = false;
    for (const auto& [j, i] : cheaper) {
      Path p = best.path;
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
      ScoredPath c = score_island_best(cost, best.island, std::move(p));
      if (c.cost.flyable && c.cost.min_clearance_m >= floor_m && c.cost.J_total < best.cost.J_total) {
        c.merged_waypoints = best.merged_waypoints;
        best = std::move(c);
        dropped = true;
        break;
      }
    }
    if (!dropped) break;
  }
  return best;
}

ScoredPath finish_plan(const mission::Mission& mission, const cost::CostModel& cost,
                       const std::vector<ScoredPath>& islands) {
  std::vector<ScoredPath> flown;
  flown.reserve(islands.size());
  for (const auto& s : islands) flown.push_back(as_flown(mission, cost, s));
  ScoredPath best = drop_needless_waypoints(mission, cost, flown[select_best(flown)]);
  best = repair_for_flight(mission, cost, std::move(best));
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
