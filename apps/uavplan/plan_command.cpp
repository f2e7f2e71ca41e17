#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/planner.hpp"

namespace uavplan::cli {

namespace {

struct PlanArgs {
  std::string mission;
  std::optional<std::string> algorithm;
  std::optional<std::uint64_t> seed;
  std::optional<int> islands, particles, iterations, waypoints;
  std::vector<std::string> params;  // NAME=VALUE algorithm options
  bool energy_ignored = false;
  std::string out = "out";
};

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
  if (a.algorithm) m.planner.algorithm = *a.algorithm;
  if (a.seed) m.planner.seed = *a.seed;
  if (a.islands) m.planner.islands = *a.islands;
  if (a.particles) m.planner.particles = *a.particles;
  if (a.iterations) m.planner.iterations = *a.iterations;
  if (a.waypoints) m.planner.waypoints = *a.waypoints;
  for (const auto& p : a.params) apply_param(p, m);
  if (m.planner.migration.migrants >= m.planner.particles) m.planner.migration.migrants = m.planner.particles - 1;
}

void print_summary(const mission::Mission& m, const planning::PlanResult& r, const std::string& out_dir,
                   bool wrote_wpl) {
  const auto& c = r.cost;
  std::printf("mission     %s\n", m.name.c_str());
  std::printf("planner     %s, %d island(s) x %d particles x %d iterations, seed %llu%s\n", r.algorithm.c_str(),
              r.islands, m.planner.particles, m.planner.iterations, static_cast<unsigned long long>(r.seed),
              r.energy_ignored ? ", energy ignored" : "");
  std::printf("result      %s, %s (stop: %s)\n", c.feasible ? "feasible" : "NOT feasible",
              c.collision_free ? "collision-free" : "COLLIDES", optim::to_string(r.stop));
  std::printf("J_total     %.4f  (range %.3f + safe %.3f + task %.3f + energy %.3f)\n", c.J_total, c.J_range, c.J_safe,
              c.J_task, c.J_total - c.J_range - c.J_safe - c.J_task);
  std::printf("length      %.2f m, energy %.0f J (%.2f %% of the battery), min clearance %.2f m\n", c.length_m,
              c.energy_J, 100 * c.J_energy, r.min_clearance_m);
  std::printf("search      %zu evaluations in %.3f s\n", r.evaluations, r.wall_time_s);
  std::printf("wrote       %s/result.json%s\n", out_dir.c_str(),
              wrote_wpl ? (", " + out_dir + "/mission.waypoints").c_str() : " (no mission.waypoints: ENU mission)");
}

int run_plan(const PlanArgs& args) {
  mission::Mission m;
  try {
    m = mission::load_mission_file(args.mission);
    apply_overrides(args, m);
  } catch (const mission::MissionError& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    return kBadInput;
  }
  if (!optim::find_algorithm(m.planner.algorithm)) {
    std::fprintf(stderr, "uavplan: --algorithm: unknown algorithm '%s'\n", m.planner.algorithm.c_str());
    return kBadInput;
  }

  planning::PlanResult result;
  try {
    ProgressBar bar(m.planner.algorithm, m.planner.iterations);
    const optim::Termination termination(
        optim::Termination::Clock::now() +
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(m.planner.deadline_s)));
    result =
        planning::plan_mission(m, {args.energy_ignored}, termination, [&](int t, double best) { bar.update(t, best); });
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    return kBadInput;
  }

  // Everything is rendered before anything is written, and each file is
  // replaced atomically: no half-written output.
  try {
    std::filesystem::create_directories(args.out);
    const std::string json = io::plan_result_to_json(m, result).dump(2) + "\n";
    std::optional<std::string> wpl;
    if (m.geo) wpl = io::to_qgc_wpl(m, result.path);
    io::write_file_atomically(args.out + "/result.json", json);
    if (wpl) io::write_file_atomically(args.out + "/mission.waypoints", *wpl);
    print_summary(m, result, args.out, wpl.has_value());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavplan: --out %s: %s\n", args.out.c_str(), e.what());
    return kBadInput;
  }
  return result.cost.feasible ? kSuccess : kNoFeasiblePath;
}

}  // namespace

Action add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd =
      app.add_subcommand("plan", "Plan a mission in this process and write result.json and mission.waypoints");
  cmd->add_option("MISSION", args->mission, "Mission file (YAML, see mission-file.md)")->required();
  cmd->add_option("--algorithm", args->algorithm, "gepso | pso | theta-pso | tlbo (default: the mission's)");
  cmd->add_option("--seed", args->seed, "Random seed (default: the mission's)");
  cmd->add_option("--islands", args->islands, "Number of islands")->check(CLI::Range(1, 256));
  cmd->add_option("--particles", args->particles, "Particles per island")->check(CLI::Range(2, 10000));
  cmd->add_option("--iterations", args->iterations, "Iterations")->check(CLI::Range(1, 1000000));
  cmd->add_option("--waypoints", args->waypoints, "Inner waypoints N")->check(CLI::Range(1, 64));
  cmd->add_option("--param", args->params, "Algorithm option NAME=VALUE (repeatable), e.g. refine_evals=2000");
  cmd->add_flag("--energy-ignored", args->energy_ignored, "Plan with p_energy = 0 (energy still reported)");
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  return [args] { return run_plan(*args); };
}

}  // namespace uavplan::cli
