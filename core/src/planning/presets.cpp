#include "uavplan/planning/presets.hpp"

#include <stdexcept>

#include "uavplan/optim/particle_swarm.hpp"
#include "uavplan/optim/registry.hpp"

namespace uavplan::planning {

const std::vector<Preset>& presets() {
  // The default's options, each measured on its own in docs/results.md:
  // seed_routes starts 10 % of the particles on the tangent-graph routes
  // (the swarm then only refines), init_line starts the rest around the
  // straight line, vrand_decay damps GEPSO's random-velocity term so that
  // the swarm can settle; margin keeps vehicle.warn_clearance_m beyond
  // r + r_safe where the map allows it (planning_margin.hpp); refine_evals
  // polishes each island's best by compass search (the slalom: 1.0101 -> 1.0083);
  // prune_waypoints drops the waypoints the flight does not need (ArduCopter
  // slows at each: selection.hpp); route_candidates offers the shortest
  // tangent route, flown, beside the islands' bests (route_polish.hpp: the
  // orchard block 1.0345 -> 1.0098 x the optimum).
  static const std::vector<Preset> all{
      {kDefaultPreset,
       "gepso",
       {{"seed_routes", 0.1},
        {"init_line", 0.1},
        {"vrand_decay", 1},
        {"repair_band", 1},
        {"margin", 1},
        {"refine_evals", 1500},
        {"prune_waypoints", 1},
        {"route_candidates", 1}},
       "GEPSO seeded with the reference routes of the tangent visibility graph, the rest of the swarm around "
       "the straight line, v_rand damped: the best configuration measured"},
      {"paper", "gepso", {}, "the paper's GEPSO exactly: Table 1, box-uniform initialisation"}};
  return all;
}

const Preset* find_preset(const std::string& name) {
  for (const Preset& p : presets())
    if (p.name == name) return &p;
  return nullptr;
}

std::string preset_names() {
  std::string out;
  for (const Preset& p : presets()) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

bool is_planner_name(const std::string& name) {
  return find_preset(name) != nullptr || optim::find_algorithm(name) != nullptr;
}

mission::PlannerSettings with_preset(mission::PlannerSettings planner, const std::string& name, bool algorithm_chosen) {
  const Preset* preset = find_preset(name);
  if (!preset) throw std::invalid_argument("unknown preset '" + name + "' (expected one of " + preset_names() + ")");
  if (!algorithm_chosen) planner.algorithm = preset->algorithm;
  const bool same_algorithm = planner.algorithm == preset->algorithm;
  for (const auto& [key, value] : preset->params)
    if (same_algorithm || optim::is_seeding_option(key)) planner.params.emplace(key, value);  // the user's win
  planner.preset = preset->name;
  return planner;
}

}  // namespace uavplan::planning
