#include "uavplan/planning/planner.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "uavplan/planning/global_planner.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/reference_routes.hpp"

namespace uavplan::planning {

optim::SwarmSettings swarm_settings(const mission::PlannerSettings& planner) {
  optim::SwarmSettings s;
  s.particles = static_cast<std::size_t>(planner.particles);
  s.iterations = planner.iterations;
  s.seed = planner.seed;
  s.params = planner.params;
  return s;
}

namespace {
double seed_share(const mission::Mission& m) {
  const auto it = m.planner.params.find("seed_routes");
  return it == m.planner.params.end() ? 0.0 : it->second;
}
}  // namespace

bool needs_routes(const mission::Mission& mission) { return mission.planner.waypoints == 0 || seed_share(mission) > 0; }

optim::SwarmSettings swarm_settings(const mission::Mission& mission, int waypoints,
                                    const std::vector<ReferenceRoute>* known) {
  optim::SwarmSettings s = swarm_settings(mission.planner);
  const auto& params = mission.planner.params;
  const double share = seed_share(mission);
  if (share <= 0) return s;
  const double jitter = params.count("seed_jitter_m") ? params.at("seed_jitter_m") : 0.3;
  // Checked before anything is allocated (seed_routes = 1e15 would ask for
  // terabytes before the algorithm's own check).
  if (!(share <= 1)) throw std::invalid_argument("seed_routes: expected 0..1 (a share of the particles)");
  if (!(jitter >= 0 && jitter <= 100)) throw std::invalid_argument("seed_jitter_m: expected 0..100 m");
  const std::vector<ReferenceRoute> computed = known ? std::vector<ReferenceRoute>{} : reference_routes(mission);
  const auto& routes = known ? *known : computed;
  if (routes.empty()) return s;
  const auto count = static_cast<std::size_t>(std::lround(share * static_cast<double>(s.particles)));
  const auto& area = mission.world.area;
  std::mt19937_64 rng(mission.planner.seed ^ 0x5eed5eedULL);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < count; ++i) {
    std::vector<double> x = route_to_decision(routes[i % routes.size()], waypoints);
    if (i >= routes.size())  // the routes themselves, then jittered copies
      for (std::size_t d = 0; d < x.size(); ++d) x[d] += (d % 3 == 2 ? 0.3 : 1.0) * jitter * u(rng);
    for (std::size_t d = 0; d < x.size(); d += 3) {
      x[d] = std::clamp(x[d], area.x_min_m, area.x_max_m);
      x[d + 1] = std::clamp(x[d + 1], area.y_min_m, area.y_max_m);
      x[d + 2] = std::clamp(x[d + 2], 0.0, area.height_m);
    }
    s.seeds.push_back(std::move(x));
  }
  return s;
}

std::vector<ReferenceRoute> seeding_routes(const mission::Mission& mission) {
  return searched_mission(mission, true).routes;
}

int resolved_waypoints(const mission::Mission& mission, const std::vector<ReferenceRoute>* routes) {
  if (mission.planner.waypoints > 0) return mission.planner.waypoints;
  // At most what the swarms may allocate, known before they are.
  const int most = mission::limits::max_waypoints(mission.planner.islands, mission.planner.particles);
  return waypoints_for(routes ? *routes : seeding_routes(mission), most).value_or(std::min(10, std::max(3, most)));
}

island::MigrationPolicy migration_policy(const mission::PlannerSettings& planner) {
  return {planner.migration.interval, planner.migration.migrants,
          std::chrono::milliseconds(planner.migration.timeout_ms)};
}

bool is_sampling_planner(const std::string& a) { return a == kRrtStar || a == kInformedRrtStar || a == kBitStar; }

PlanResult plan_mission(const mission::Mission& mission, const PlanOptions& options,
                        const optim::Termination& termination, const optim::ProgressFn& progress) {
  return make_planner(mission.planner.algorithm)->plan(mission, options, termination, progress);
}

mission::Mission without_margin(const mission::Mission& mission) {
  mission::Mission m = mission;
  m.planner.params["margin"] = 0;
  return m;
}

}  // namespace uavplan::planning
