#include "uavplan/planning/flight_repair.hpp"

#include <algorithm>
#include <cmath>

#include "uavplan/cost/flight_checks.hpp"
#include "uavplan/planning/speed_choice.hpp"

namespace uavplan::planning {

namespace {

// Largest amount segment j goes below z_min (low) and above z_max (high),
// sampled like the flight checks.
std::pair<double, double> band_excess(const mission::Mission& m, const Vec3& a, const Vec3& b) {
  const double length = (b - a).norm();
  const auto steps = static_cast<int>(std::min(1e5, std::ceil(length / cost::kFlightCheckSpacingM)));
  double low = 0, high = 0;
  for (int i = 0; i <= steps; ++i) {
    const Vec3 p = steps == 0 ? a : Vec3(a + (static_cast<double>(i) / steps) * (b - a));
    const double h = p.z() - m.world.terrain.height_at(p.x(), p.y());
    low = std::max(low, m.band.min_m - h);
    high = std::max(high, h - m.band.max_m);
  }
  return {low, high};
}

}  // namespace

ScoredPath repair_for_flight(const mission::Mission& m, const cost::CostModel& cost, ScoredPath best) {
  const auto it = m.planner.params.find("repair_band");
  if (it == m.planner.params.end() || it->second == 0 || best.cost.within_band || best.path.size() < 3) return best;
  Path path = best.path;
  for (int pass = 0; pass < 5; ++pass) {
    bool changed = false;
    Path next = path;
    for (std::size_t j = 0; j + 1 < path.size(); ++j) {
      const auto [low, high] = band_excess(m, path[j], path[j + 1]);
      if (low > 0 && high > 0) continue;  // both ways at once: nothing a shift can mend
      const double shift = low > 0 ? low + 0.01 : high > 0 ? -(high + 0.01) : 0.0;
      if (shift == 0) continue;
      for (std::size_t k : {j, j + 1})
        if (k > 0 && k + 1 < path.size()) {  // start and goal stay
          next[k].z() = std::clamp(next[k].z() + shift, 0.0, m.world.area.height_m);
          changed = true;
        }
    }
    if (!changed) break;
    path = std::move(next);
  }
  const auto speeds = planned_speeds(cost, path);
  const auto repaired = cost.breakdown(path, speeds);
  const bool better = repaired.within_band && repaired.collision_free >= best.cost.collision_free &&
                      repaired.feasible >= best.cost.feasible && repaired.above_terrain >= best.cost.above_terrain;
  if (better) {
    best.path = std::move(path);
    best.speeds = speeds;
    best.cost = repaired;
  }
  return best;
}

}  // namespace uavplan::planning
