#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "flight_report.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/path_file.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/io/speed_commands.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/landing_check.hpp"

namespace uavplan::cli {

namespace {

struct EvaluateArgs {
  std::string mission;
  std::string path;
  bool energy_ignored = false;
};

// How far a read-back end may be from the mission's start or goal: the
// vehicle files hold positions to 0.1 mm, CSV files whatever the user typed.
constexpr double kEndToleranceM = 0.01;

bool is_vehicle_file(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return false;
  return text.compare(first, 7, "QGC WPL") == 0 || text.find("\"fileType\"") != std::string::npos;
}

// The path and the speeds it is flown at (cost-model.md 4e): a CSV's fourth
// column, a momentum result.json's speeds_mps, a vehicle file's
// DO_CHANGE_SPEED commands (horizontal speeds); none: the cruise speed.
io::PathWithSpeeds read_any_path(const mission::Mission& m, const std::string& file) {
  const std::string text = mission::read_regular_file(file, mission::limits::kMaxMissionFileBytes);
  const bool paper = m.vehicle.energy.model == mission::EnergyModelKind::paper;
  if (!is_vehicle_file(text)) {
    auto p = io::parse_path_with_speeds(file, text);
    if (paper && !p.speeds.empty())
      throw std::runtime_error(file + (p.speeds_from_momentum_result ? ": a momentum-model result" : "") +
                               ": gives speeds, but the mission's energy model is paper, which flies the cruise "
                               "speed only (cost-model.md 4e)");
    return p;
  }
  if (!m.geo) throw std::runtime_error(file + ": a vehicle file needs a mission with a geodetic reference");
  std::vector<std::optional<double>> commanded;
  io::PathWithSpeeds p{io::read_vehicle_file(m, file, text, &commanded), {}, false};
  if (!paper) {
    // A climb or descent in place flies at the autopilot's vertical limit;
    // where nothing is commanded, at the cruise speed.
    p.speeds = io::speeds_from_commands(p.path, commanded, m.vehicle.cruise_speed_mps, m.vehicle.airspeed_max_mps);
  }
  return p;
}

// The path must join the mission's start and goal: name the gap otherwise.
void check_ends(const mission::Mission& m, const std::string& file, const Path& path) {
  for (const Vec3& p : path)
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > mission::limits::kMaxCoordinateM)
      throw std::runtime_error(file + ": a point is not finite or more than 100 km from the area");
  if (const auto why = planning::misplaced_ends(m, path, kEndToleranceM)) throw std::runtime_error(file + ": " + *why);
}

int run_evaluate(const EvaluateArgs& args) {
  return exit_code_of([&] {
    const mission::Mission m = mission::load_mission_file(args.mission);
    const auto flown = read_any_path(m, args.path);
    const Path& path = flown.path;
    check_ends(m, args.path, path);
    const cost::CostModel cost(m, args.energy_ignored ? 0.0 : m.weights.energy);
    const auto b = cost.breakdown(path, flown.speeds);
    nlohmann::json j = io::breakdown_to_json(b);
    j["battery_margin_J"] = m.vehicle.energy.e_max_j - b.energy_J;
    const auto problems = flyability_problems(m, path, b);
    j["problems"] = problems;
    j["warnings"] = flight_warnings(m, path, b);
    std::printf("%s\n", j.dump(2).c_str());
    for (const auto& p : problems) std::fprintf(stderr, "uavplan: not flyable: %s\n", p.c_str());
    return b.flyable ? kSuccess : kNoFeasiblePath;
  });
}

}  // namespace

Action add_evaluate_command(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Score a path with the cost model and the flight checks; prints one JSON object (exit 3: not flyable)");
  cmd->add_option("MISSION", args->mission, "Mission file")->required();
  cmd->add_option("PATH", args->path,
                  "CSV of x,y,z lines (ENU, start and goal included; a 4th column on every row but the goal's: "
                  "that segment's speed in m/s; a first row x,y,z[,speed] is a header), a result.json, or a vehicle "
                  "file as a GCS saved it (Mission Planner .waypoints, QGroundControl .plan; speeds from its "
                  "DO_CHANGE_SPEED items)")
      ->required();
  cmd->add_flag("--energy-ignored", args->energy_ignored, "Score with p_energy = 0");
  return [args] { return run_evaluate(*args); };
}

}  // namespace uavplan::cli
