// `uavplan optimum`: the exact energy-ignored optimum and the energy optimum.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>

#include <atomic>
#include <csignal>
#include <thread>

#include "commands.hpp"
#include "convert.hpp"
#include "flight_report.hpp"
#include "output_stage.hpp"
#include "plan_parts.hpp"
#include "planning_client.hpp"
#include "plots.hpp"
#include "progress_bar.hpp"
#include "report.hpp"
#include "run_identity.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/gis_layers.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/energy_optimum.hpp"
#include "uavplan/planning/flight_repair.hpp"
#include "uavplan/planning/mission_legs.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/planning/selection.hpp"
#include "uavplan/planning/speed_choice.hpp"
#include "uavplan/planning/waypoint_acceptance.hpp"

namespace uavplan::cli {

namespace {

// The least energy to fly the mission (planning/energy_optimum.hpp): the
// reference the energy-aware plan is measured against, where it applies.
void print_energy_optimum(const mission::Mission& m) {
  const auto e = planning::energy_optimum(m);
  if (!e) {
    std::printf(
        "energy      no energy optimum here (it needs the momentum model, flat terrain and start and goal "
        "at one height above it)\n");
    return;
  }
  const auto& best = e->best();
  const auto [slow, fast] = best.speeds.empty() ? std::pair{m.vehicle.cruise_speed_mps, m.vehicle.cruise_speed_mps}
                                                : std::pair{*std::min_element(best.speeds.begin(), best.speeds.end()),
                                                            *std::max_element(best.speeds.begin(), best.speeds.end())};
  std::printf(
      "energy      %.1f J at least: a %.2f m route at %.1f-%.1f m/s, ramps included (K = %d points per "
      "tree, %zu refinements)\n",
      best.flown_energy_j, best.length_m, slow, fast, best.points_per_circle, e->steps.size());
}

// `uavplan optimum`: the exact energy-ignored optimum on flat terrain (the
// tangent visibility graph), its length, and its path written like a plan.
int run_optimum(const PlanArgs& args) {
  mission::Mission m;
  RunIdentity id;
  try {
    m = load_identified(args.mission, id);
  } catch (const mission::MissionError& e) {
    std::fprintf(stderr, "uavplan: %s\n", io::printable(e.what()).c_str());
    return kBadInput;
  }
  if (planning::has_legs(m)) return run_optimum_legs(args, m);
  planning::RouteOptions exact;
  exact.count = 1;
  exact.margin_m = 0;
  exact.full_graph_limit = 3000;  // beyond: the corridor method, near-optimal (said below)
  const auto began = std::chrono::steady_clock::now();
  const auto best = planning::reference_routes(m, exact);
  if (best.empty()) {
    std::fprintf(stderr, "uavplan: %s\n", planning::no_route_reason(m).value_or("no route exists").c_str());
    return kNoFeasiblePath;
  }
  // The path a vehicle is given keeps the warning clearance: one on the
  // circles touches them, and one a centimetre off them has corners closer
  // than the autopilot's acceptance radius.
  planning::RouteOptions near = exact;
  near.margin_m = std::max(0.01, m.vehicle.warn_clearance_m);
  const auto flyable = planning::reference_routes(m, near);
  planning::PlanResult r;
  r.algorithm = "optimum";
  r.energy_ignored = true;
  r.path = flyable.empty() ? best.front().polyline : flyable.front().polyline;
  const cost::CostModel scoring(m, 0.0);
  r.cost = scoring.breakdown(r.path);
  // ArduCopter's blends cut each corner inwards: where the flight of the
  // route enters a tree's r + r_safe or leaves the field, its corners move
  // out until it does not (the printed optimum stays the route's).
  if (!r.cost.flyable) {
    const auto cleared = planning::repair_clearance(m, scoring, {0, r.path, r.cost, {}});
    r.path = cleared.path;
    r.cost = cleared.cost;
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  const bool flat = m.world.terrain.is_flat() && std::abs(m.start.z() - m.goal.z()) < 1e-9;
  if (!args.json) {
    std::printf("optimum     %.6f m around the obstacles (r + r_safe), start to goal%s%s\n", best.front().length_2d_m,
                flat ? "" : " (horizontal length: the terrain is not flat or start and goal differ in height)",
                best.front().exact ? "" : " (near-optimal: over 3000 obstacles, the exact graph of a corridor)");
    if (const int corners = best.front().field_corners; corners > 0)
      std::printf(
          "bound       at least %.6f m: the route turns at %d corner(s) of the field, each taken %.0f cm inside\n",
          best.front().length_2d_m - 2 * planning::kReflexCornerInsetM * corners, corners,
          100 * planning::kReflexCornerInsetM);
    // The route was laid near.margin_m outside the circles; its straight
    // chords cut the arcs, so the clearance the checks measure is less.
    std::printf(
        "path        %zu points, %.4f m as flown, routed %.2f m outside the circles (vehicle.warn_clearance_m); "
        "its corners cut the arcs, so its clearance is %.2f m\n",
        r.path.size(), r.cost.length_m, near.margin_m, r.cost.min_clearance_m);
    print_energy_optimum(m);
  }
  PlanArgs out = args;
  std::optional<planning::Comparison> none;
  id.planned_by = "this process (uavplan optimum: the tangent visibility graph)";
  return write_plan_outputs(out, m, r, none, kSuccess, id);
}

}  // namespace

Action add_optimum_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "optimum", "The exact shortest path around the obstacles (energy-ignored, flat terrain): length, path and files");
  cmd->add_option("MISSION", args->mission, "Mission file (YAML, see docs/mission-file.md)")->required();
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_flag("--json", args->json, "Print the summary as one JSON object on stdout");
  return [args] { return with_json_summary(*args, run_optimum(*args)); };
}

}  // namespace uavplan::cli
