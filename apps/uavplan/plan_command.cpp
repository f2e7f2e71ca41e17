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
#include "mission_ranges.hpp"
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
#include "uavplan/planning/mission_legs.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/planning/speed_choice.hpp"
#include "uavplan/planning/waypoint_acceptance.hpp"

namespace uavplan::cli {

std::atomic<bool> g_cancel{false};

// --json: a run that ended before its outputs (bad input, no route, a
// system error) still prints one object, with the exit code; why is on
// stderr. And the earlier run's outputs are set aside (plan_parts.hpp).
int with_json_summary(const PlanArgs& args, int code) {
  std::set<std::string> retired;
  if (!g_outputs_committed && !g_outputs_refused) try {
      retired = retire_outputs(args.out);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "uavplan: %s\n", io::printable(e.what()).c_str());
    }
  // Said on stdout: an error is stderr's one line.
  if (!retired.empty() && !args.json) {
    std::string names;
    for (const auto& n : retired) names += (names.empty() ? "" : ", ") + n;
    std::printf("retired     this run wrote no files: the earlier plan's in %s (%s) are set aside in %s\n",
                io::printable(args.out).c_str(), io::printable(names).c_str(),
                io::printable(args.out + "/.uavplan-retired").c_str());
  }
  if (args.json && !g_json_printed) {
    nlohmann::json j{{"exit_code", code}, {"outputs_written", false}};
    j["retired"] = retired;
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  }
  return code;
}
extern "C" void on_interrupt(int) { g_cancel.store(true); }

// Loads the mission file once: the bytes the plan is made from are the
// bytes the report's SHA-256 is of.
mission::Mission load_identified(const std::string& file, RunIdentity& id) {
  const std::string text = mission::read_regular_file(file, mission::limits::kMaxMissionFileBytes);
  id = identify_run(file, text);
  mission::Mission m = mission::load_mission_text(text, file);
  identify_inputs(id, m.input_files);
  return m;
}

namespace {

// NAME=VALUE into the mission's planner.params; throws MissionError.
void apply_param(const std::string& text, mission::Mission& m) {
  const auto eq = text.find('=');
  double value = 0;
  std::size_t used = 0;
  try {
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument(text);
    value = std::stod(text.substr(eq + 1), &used);
  } catch (const std::exception&) {
    throw mission::MissionError("--param " + text + ": expected NAME=NUMBER");
  }
  if (used != text.size() - eq - 1 || !std::isfinite(value))
    throw mission::MissionError("--param " + text + ": expected NAME=NUMBER");
  m.planner.params[text.substr(0, eq)] = value;
}

void apply_overrides(const PlanArgs& a, mission::Mission& m) {
  // "default": leave the choice to the pool's latched default planner.
  if (a.algorithm) {
    m.planner.algorithm = *a.algorithm == "default" ? "" : *a.algorithm;
    m.planner.algorithm_given = true;
  }
  if (a.seed) m.planner.seed = *a.seed;
  if (a.islands) m.planner.islands = *a.islands;
  if (a.particles) m.planner.particles = *a.particles;
  if (a.iterations) m.planner.iterations = *a.iterations;
  if (a.waypoints) m.planner.waypoints = *a.waypoints;
  if (a.deadline_s) m.planner.deadline_s = *a.deadline_s;
  for (const auto& p : a.params) apply_param(p, m);
  // Through the pool, a plan that names no planner (no --algorithm or
  // --preset, no planner.algorithm or planner.preset in the mission) gets
  // the pool's default planner (set-default-planner, launch --preset): the
  // request carries neither, and the estimator fills them in.
  const bool named = a.preset || a.algorithm || m.planner.algorithm_given || !m.planner.preset.empty();
  if (a.via == "dds" && !named) {
    m.planner.algorithm.clear();
    m.planner.preset.clear();
  }
  // The preset last: the user's algorithm and options win over it.
  const std::string preset = a.preset.value_or(m.planner.preset.empty() ? planning::kDefaultPreset : m.planner.preset);
  if (!m.planner.algorithm.empty() && !planning::is_sampling_planner(m.planner.algorithm)) try {
      m.planner = planning::with_preset(m.planner, preset, m.planner.algorithm_given);
    } catch (const std::invalid_argument& e) {
      throw mission::MissionError(std::string("--preset: ") + e.what());
    }
  // waypoints: auto stays 0 (auto) on the wire too: the estimator resolves
  // it from the routes it computes once for the request.
  if (m.planner.migration.migrants >= m.planner.particles) m.planner.migration.migrants = m.planner.particles - 1;
  mission::check_planner_budget(m.planner);
}

int run_plan(const PlanArgs& args) {
  mission::Mission m;
  RunIdentity id;
  try {
    m = load_identified(args.mission, id);
    apply_overrides(args, m);
  } catch (const mission::MissionError& e) {
    std::fprintf(stderr, "uavplan: %s\n", io::printable(e.what()).c_str());
    return kBadInput;
  }
  // No output may replace an input (issue 28: --out . beside a tree survey
  // named mission.kml): said before any planning.
  if (const std::string why = input_among_outputs(args.out, owned_outputs(), run_inputs(args, m)); !why.empty()) {
    std::fprintf(stderr, "uavplan: %s\n", io::printable(why).c_str());
    return kBadInput;
  }
  if (planning::has_legs(m)) {
    // The loader's notes (an obstacle far outside the area, ref_alt_m from
    // the DEM), as the summary of one leg prints them; said before planning.
    if (!args.json)
      for (const auto& note : m.notes) std::printf("note        %s\n", io::printable(note).c_str());
    return plan_mission_legs(args, m, id);
  }
  if (m.planner.algorithm.empty() && args.via != "dds") {
    std::fprintf(stderr, "uavplan: --algorithm default needs --via dds (the pool keeps the default)\n");
    return kBadInput;
  }
  if (planning::is_sampling_planner(m.planner.algorithm) && args.via == "dds") {
    std::fprintf(stderr, "uavplan: rrtstar runs in this process (or in the comparator), not in the planner pool\n");
    return kBadInput;
  }
  if (!m.planner.algorithm.empty() && !planning::is_sampling_planner(m.planner.algorithm) &&
      !optim::find_algorithm(m.planner.algorithm)) {
    std::string names;
    for (const auto& n : optim::algorithm_names()) names += n + ", ";
    std::fprintf(stderr,
                 "uavplan: --algorithm: unknown algorithm '%s'; expected one of %srrtstar, informed-rrtstar, bitstar\n",
                 m.planner.algorithm.c_str(), names.c_str());
    return kBadInput;
  }

  // No swarm can find what does not exist: say so at once (plan_mission
  // finds out itself when it computes the routes anyway, and through the
  // pool the estimator does, once for the request).
  if (!planning::is_sampling_planner(m.planner.algorithm) && args.via != "dds" && !planning::needs_routes(m))
    if (const auto why = planning::no_route_reason(m)) {
      std::fprintf(stderr, "uavplan: %s\n", why->c_str());
      return kNoFeasiblePath;
    }

  if (args.via == "dds" && args.requests > 1) return exit_code_of([&] { return plan_many_via_dds(args, m); });

  planning::PlanResult result;
  std::optional<planning::Comparison> comparison;
  int comparison_failed = kSuccess;  // the plan stands; the exit code says the comparison did not
  try {
    if (args.via == "dds") {
      // The planning margin's fallback is the estimator's (one round trip).
      const int code = plan_via_dds(args, m, result, comparison, id.planned_by);
      if (code != kSuccess && result.path.empty()) return code;
      comparison_failed = code;
    } else {
      ProgressBar bar(m.planner.algorithm, m.planner.iterations);
      const optim::Termination termination(
          optim::Termination::Clock::now() +
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(m.planner.deadline_s)));
      result = planning::plan_mission(m, {args.energy_ignored}, termination,
                                      [&](int t, double best) { bar.update(t, best); });
      bar.finish();
      if (args.compare) {
        comparison = planning::compare_with_baselines(m, result, planning::baseline_budget(m, result, std::nullopt));
        if (!args.energy_ignored) comparison->energy_ignored = planning::plan_energy_ignored_twin(m, termination);
      }
    }
  } catch (const planning::NoRouteError& e) {
    std::fprintf(stderr, "uavplan: %s\n", io::printable(e.what()).c_str());
    return kNoFeasiblePath;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "uavplan: %s\n", io::printable(e.what()).c_str());
    return kBadInput;
  }

  return write_plan_outputs(args, m, result, comparison, comparison_failed, id);
}

// Every name --algorithm takes, from the registry: the swarms and OMPL's planners.
std::string algorithm_help() {
  std::string names;
  for (const auto& n : optim::algorithm_names()) names += n + " | ";
  return names + planning::kRrtStar + " | " + planning::kInformedRrtStar + " | " + planning::kBitStar +
         " (OMPL, in this process), or 'default' (the pool's default planner, with --via dds; also what a plan "
         "through the pool gets when neither the mission nor the command line names a planner)";
}

}  // namespace

Action add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd =
      app.add_subcommand("plan",
                         "Plan a mission (in this process, or --via dds through the services) and write its files: "
                         "result.json, mission.waypoints, mission.plan, KML, GeoJSON, plots, report.html");
  cmd->add_option("MISSION", args->mission, "Mission file (YAML, see docs/mission-file.md)")->required();
  cmd->add_option("--preset", args->preset,
                  "Named algorithm + options: default (the best measured; used when none is named) | paper (the "
                  "paper's GEPSO exactly, for reproduction)");
  cmd->add_option("--algorithm", args->algorithm, algorithm_help());
  cmd->add_option("--seed", args->seed, "Random seed, 0 or more (default: the mission's)")
      ->check(mission_range<std::uint64_t>("planner.seed"));
  cmd->add_option("--islands", args->islands, "Number of islands")->check(mission_range<int>("planner.islands"));
  cmd->add_option("--particles", args->particles, "Particles per island")
      ->check(mission_range<int>("planner.particles"));
  cmd->add_option("--iterations", args->iterations, "Iterations")->check(mission_range<int>("planner.iterations"));
  cmd->add_option("--waypoints", args->waypoints,
                  "Inner waypoints N (" + mission::expected_text(mission::parameter("planner.waypoints")) +
                      "), or 0 for auto (from the reference routes)")
      ->check(mission_range<int>("planner.waypoints"));
  cmd->add_option("--param", args->params, "Algorithm option NAME=VALUE (repeatable), e.g. refine_evals=2000");
  cmd->add_flag("--energy-ignored", args->energy_ignored, "Plan with p_energy = 0 (energy still reported)");
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_option("--via", args->via, "local: plan in this process; dds: through the running services")
      ->check(CLI::IsMember({"local", "dds"}))
      ->capture_default_str();
  args->node.profile = UAVPLAN_DEFAULT_PROFILE;
  args->node.name = "uavplan-client";
  cmd->add_option("--domain", args->node.domain, "DDS domain id (with --via dds)")->check(CLI::Range(0, 232));
  cmd->add_option("--profile", args->node.profile, "Fast DDS XML profile (with --via dds)")->capture_default_str();
  cmd->add_option("--cancel-after-ms", args->cancel_after_ms, "Cancel the request after this many ms (for tests)");
  cmd->add_flag("--compare", args->compare,
                "Also run OMPL RRT*, informed RRT* and BIT* at the same wall time each, in the world and with the "
                "plan's margin (with --via dds: by uavplan-comparator), and the same plan energy-ignored; prints "
                "them side by side and writes comparison.json");
  cmd->add_flag("--force-unsafe", args->force_unsafe,
                "Write the vehicle file even for a path that is not flyable, as mission.UNSAFE-NOT-FLYABLE.waypoints");
  cmd->add_flag("--json", args->json,
                "Print the summary as one JSON object on stdout (files, checks, costs, problems, exit code)");
  cmd->add_option("--deadline", args->deadline_s,
                  "Planning deadline in seconds (default: the mission's planner.deadline_s)")
      ->check(mission_range<double>("planner.deadline_s"));
  cmd->add_option("--queue-wait", args->max_queue_s,
                  "With --via dds: the longest the request may wait in the estimator's queue before the deadline "
                  "starts (default: the estimator's bound); then it is answered BUSY. A mission of several legs "
                  "is sent again while the estimator is at its bound of missions, this long (default 30 s)")
      ->check(CLI::Range(0.0, 3600.0));
  cmd->add_option("--requests", args->requests, "With --via dds: send N requests at once (seeds seed..seed+N-1)")
      ->check(CLI::Range(1, 100));
  return [args] { return with_json_summary(*args, run_plan(*args)); };
}

}  // namespace uavplan::cli
