#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "flight_report.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/cost/held_flight.hpp"
#include "uavplan/io/autopilot_params.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/path_file.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/io/speed_commands.hpp"
#include "uavplan/io/vehicle_mission.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/landing_check.hpp"

namespace uavplan::cli {

namespace {

struct EvaluateArgs {
  std::string mission;
  std::string path;
  std::string params;  ///< an ArduCopter parameter file the vehicle flies with (overrides the mission's keys)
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

// What `evaluate` scores: the path, its speeds, and for a vehicle file
// where ArduCopter stops and holds and how the mission ends.
struct Flight {
  io::PathWithSpeeds flown;
  std::optional<io::VehicleMission> vehicle;  // a vehicle file's reading
};

// The path and the speeds it is flown at (cost-model.md 4e): a CSV's fourth
// column, a momentum result.json's speeds_mps, a vehicle file's
// DO_CHANGE_SPEED commands (horizontal speeds); none: the cruise speed.
Flight read_any_path(const mission::Mission& m, const std::string& file) {
  const std::string text = io::without_bom(mission::read_regular_file(file, mission::limits::kMaxMissionFileBytes));
  const bool paper = m.vehicle.energy.model == mission::EnergyModelKind::paper;
  if (!is_vehicle_file(text)) {
    auto p = io::parse_path_with_speeds(file, text);
    if (paper && !p.speeds.empty())
      throw std::runtime_error(io::printable(file) +
                               (p.speeds_from_momentum_result ? ": a momentum-model result" : "") +
                               ": gives speeds, but the mission's energy model is paper, which flies the cruise "
                               "speed only (cost-model.md 4e)");
    return {std::move(p), std::nullopt};
  }
  if (!m.geo)
    throw std::runtime_error(io::printable(file) + ": a vehicle file needs a mission with a geodetic reference");
  io::VehicleMission v = io::read_vehicle_mission(m, file, text);
  io::PathWithSpeeds p{v.path, {}, false};
  if (!paper) {
    // A climb or descent in place flies at the autopilot's vertical limit;
    // where nothing is commanded, at the cruise speed.
    p.speeds = io::speeds_from_commands(p.path, v.commanded, m.vehicle.cruise_speed_mps, m.vehicle.airspeed_max_mps);
  }
  return {std::move(p), std::move(v)};
}

// The path must join the mission's start and goal: name the gap otherwise.
// A file that returns to launch lands at home: its goal must be there.
void check_ends(const mission::Mission& m, const std::string& file, const Flight& f) {
  const Path& path = f.flown.path;
  for (const Vec3& p : path)
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > mission::limits::kMaxCoordinateM)
      throw std::runtime_error(io::printable(file) + ": a point is not finite or more than 100 km from the area");
  if (f.vehicle && f.vehicle->end == io::MissionEnd::return_to_launch) {
    const double gap = (m.goal.head<2>() - path.back().head<2>()).norm();
    if (gap > kEndToleranceM)
      throw std::runtime_error(io::printable(file) + ": " + f.vehicle->end_source +
                               " (NAV_RETURN_TO_LAUNCH) lands at home, " +
                               io::number_text(std::round(gap * 1000) / 1000) + " m from the mission's goal " +
                               mission::describe_position(m, m.goal));
    const Path start_only{path.front(), m.goal};
    if (const auto why = planning::misplaced_ends(m, start_only, kEndToleranceM))
      throw std::runtime_error(io::printable(file) + ": " + *why);
    return;
  }
  if (const auto why = planning::misplaced_ends(m, path, kEndToleranceM))
    throw std::runtime_error(io::printable(file) + ": " + *why +
                             (f.vehicle ? " (the flight ends at " + f.vehicle->end_source + ")" : ""));
}

// The paths evaluate scores in bounded time (issue 28: 5,000 points that
// leave the area by 141 km took over 60 s). The flight checks sample every
// 0.25 m and the paper model every V dt: a path far longer than any
// battery flies is refused before they start.
void check_work(const mission::Mission& m, const std::string& file, const Path& path) {
  double length = 0;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) length += (path[j + 1] - path[j]).norm();
  const auto& e = m.vehicle.energy;
  const double samples =
      e.model == mission::EnergyModelKind::paper ? length / (m.vehicle.cruise_speed_mps * e.dt_s) : 0.0;
  if (length > mission::limits::kMaxScoredPathM || samples > mission::limits::kMaxEnergySamples)
    throw std::runtime_error(io::printable(file) + ": the path is " + io::number_text(std::round(length / 100) / 10) +
                             " km long; uavplan scores paths of at most " +
                             io::number_text(mission::limits::kMaxScoredPathM / 1000) +
                             " km (and at most 1e8 energy samples of the paper model)");
}

int run_evaluate(const EvaluateArgs& args) {
  return exit_code_of([&] {
    mission::Mission m = mission::load_mission_file(args.mission);
    if (!args.params.empty()) {
      // The flight depends on the autopilot's parameters: score it for the ones given.
      const std::string text = mission::read_regular_file(args.params, mission::limits::kMaxMissionFileBytes);
      io::apply_arducopter_parameters(text, args.params, m.vehicle);
      mission::validate_mission(m, args.params);
    }
    const Flight f = read_any_path(m, args.path);
    const Path& path = f.flown.path;
    check_ends(m, args.path, f);
    check_work(m, args.path, path);
    const cost::CostModel cost(m, args.energy_ignored ? 0.0 : m.weights.energy);
    const auto b = f.vehicle
                       ? cost::breakdown_with_stops(m, cost, path, f.flown.speeds, f.vehicle->stop, f.vehicle->hold_s)
                       : cost.breakdown(path, f.flown.speeds);
    nlohmann::json j = io::breakdown_to_json(b);
    j["battery_margin_J"] = m.vehicle.energy.e_max_j - b.energy_J;
    const auto problems = flyability_problems(m, path, b);
    j["problems"] = problems;
    auto warnings = flight_warnings(m, path, b, false);  // a path given: no margin was planned
    if (const auto o = closest_obstacle(m, path, b)) {
      j["closest_obstacle"] = {{"id", o->id},
                               {"kind", o->building ? "building" : "tree"},
                               {"surface_distance_m", o->surface_m},
                               {"margin_beyond_r_plus_r_safe_m", o->margin_m},
                               {"leg", LegNames{}.leg(o->segment, path.size())}};
    }
    if (f.vehicle) {
      // What was read, so that a reader can see what was scored.
      double held = 0;
      for (const double h : f.vehicle->hold_s) held += h;
      j["flown_points"] = path.size();
      j["hold_s"] = held;
      j["stops"] = std::count(f.vehicle->stop.begin(), f.vehicle->stop.end(), true);
      j["mission_end"] = f.vehicle->end == io::MissionEnd::land ? "land" : "return_to_launch";
      if (held > 0)
        warnings.push_back("the holds (" + io::number_text(held) +
                           " s) are scored as hover power times their time, added to the flight profile of "
                           "cost-model.md 4c, the vehicle at rest at each hold and wherever ArduCopter stops");
      for (const auto& note : f.vehicle->notes) warnings.push_back(note);
    }
    j["warnings"] = warnings;
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    for (const auto& p : problems) std::fprintf(stderr, "uavplan: not flyable: %s\n", io::printable(p).c_str());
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
                  "file as a GCS saved it (Mission Planner .waypoints, QGroundControl .plan: every command "
                  "ArduCopter flies, holds, DO_JUMP loops, LAND and RTL; speeds from its DO_CHANGE_SPEED items; a "
                  "file whose flight cannot be scored is refused, exit 2)")
      ->required();
  cmd->add_flag("--energy-ignored", args->energy_ignored, "Score with p_energy = 0");
  cmd->add_option("--params", args->params,
                  "ArduCopter parameter file the vehicle flies with (Mission Planner NAME,VALUE or QGroundControl "
                  ".params; WPNAV_*, ANGLE_MAX): the flight is scored for these instead of the mission's keys");
  return [args] { return run_evaluate(*args); };
}

}  // namespace uavplan::cli
