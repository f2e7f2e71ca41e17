#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "flight_report.hpp"
#include "legs_checks.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/cost/held_flight.hpp"
#include "uavplan/io/autopilot_params.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/json_reader.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/path_file.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/io/speed_commands.hpp"
#include "uavplan/io/vehicle_mission.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/mission/parameters.hpp"
#include "uavplan/planning/landing_check.hpp"
#include "uavplan/planning/mission_legs.hpp"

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
Flight read_any_path(const mission::Mission& m, const std::string& file, const std::string& text) {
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

bool returns_to_launch(const Flight& f) { return f.vehicle && f.vehicle->end == io::MissionEnd::return_to_launch; }

// How far the flight ends from `to`: RETURN_TO_LAUNCH lands at home, on the
// ground, so only its place counts; any other end in all three axes.
double end_gap_m(const Flight& f, const Vec3& to) {
  const Vec3& end = f.flown.path.back();
  return returns_to_launch(f) ? (end - to).head<2>().norm() : (end - to).norm();
}

// The path must join the mission's start and goal: name the gap otherwise.
// A file that returns to launch lands at home: its goal must be there.
void check_ends(const mission::Mission& m, const std::string& file, const Flight& f) {
  const Path& path = f.flown.path;
  for (const Vec3& p : path)
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > mission::limits::kMaxCoordinateM)
      throw std::runtime_error(io::printable(file) + ": a point is not finite or more than 100 km from the area");
  if (returns_to_launch(f)) {
    const double gap = end_gap_m(f, m.goal);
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
  if (const auto why = planning::misplaced_ends(m, path, kEndToleranceM)) {
    // Where the flight ends helps only when the end is what is misplaced.
    const bool start_right = !planning::misplaced_ends(m, Path{path.front(), m.goal}, kEndToleranceM);
    throw std::runtime_error(io::printable(file) + ": " + *why +
                             (f.vehicle && start_right ? " (the flight ends at " + f.vehicle->end_source + ")" : ""));
  }
}

// The mission the file is scored on. ArduCopter takes off where it is
// armed (the file's home) to the file's TAKEOFF altitude: a vehicle file
// whose take-off is not the mission's start (the TAKEOFF altitude or home
// edited) is scored from where it takes off, with a warning; a CSV path
// must start at the start. A sortie's file of a mission of several legs
// flies back to where it took off (mission-1.waypoints of two): scored as
// that sortie, as `plan` scored it.
mission::Mission scored_mission(const mission::Mission& m, const Flight& f, std::vector<std::string>& warnings) {
  if (f.flown.path.empty()) return m;
  mission::Mission out = m;
  const Vec3& takeoff = f.flown.path.front();
  if (const double moved = (takeoff - m.start).norm(); f.vehicle && moved > kEndToleranceM) {
    out.start = takeoff;
    warnings.push_back("the file takes off to " + mission::describe_position(m, takeoff) + ", " +
                       io::number_text(std::round(moved * 100) / 100) + " m from the mission's start " +
                       mission::describe_position(m, m.start) +
                       " (its home or TAKEOFF altitude differs from the plan's): scored from where it takes off");
  }
  if (!planning::has_legs(m)) return out;
  if (end_gap_m(f, out.start) <= kEndToleranceM && end_gap_m(f, m.goal) > kEndToleranceM)
    return planning::leg_mission(out, out.start, out.start);
  return out;
}

// Which visit points the path's waypoints still visit: a file edited by
// hand may drop one, or move it, and fly safely past the job it was for.
// `whole`: the path is the whole mission (not one sortie of several), so a
// point missed is a problem (visit_reached, as `plan` checks it), else a
// warning. Returns whether every point is visited.
bool add_visit_coverage(const mission::Mission& m, const Path& path, bool whole, nlohmann::json& j,
                        std::vector<std::string>& problems, std::vector<std::string>& warnings) {
  if (!planning::has_legs(m)) return true;
  const std::vector<double> gaps = planning::visit_waypoint_gaps_m(m, path);
  std::vector<std::string> visited, missed;
  std::string missed_text, visited_text;
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    const std::string id = io::printable(m.visits.points[i].id);
    if (gaps[i] <= planning::kVisitReachM) {
      visited.push_back(id);
      visited_text += (visited_text.empty() ? "'" : ", '") + id + "'";
    } else {
      missed.push_back(id);
      missed_text +=
          (missed_text.empty() ? "'" : ", '") + id + "' (" + io::number_text(std::round(gaps[i] * 100) / 100) + " m)";
    }
  }
  j["visit_points_visited"] = visited;
  j["visit_points_missed"] = missed;
  if (missed.empty()) return true;
  const std::string text = "no waypoint within " + io::number_text(planning::kVisitReachM) + " m of visit point(s) " +
                           missed_text + " (the nearest's distance): not visited" +
                           (visited.empty() ? "" : "; visited: " + visited_text);
  if (whole)
    problems.push_back("visit_reached: " + text);
  else
    warnings.push_back(text + " (a mission of several sorties visits the rest in its other files)");
  return false;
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

// The figures, problems and closest obstacle of a scored flight, every
// failed check at its worst place named in `names`; `problems` gets them.
nlohmann::json scored_json(const mission::Mission& m, const Path& path, const cost::CostBreakdown& b,
                           const LegNames& names, const std::vector<double>& holds_s,
                           std::vector<std::string>& problems) {
  nlohmann::json j = io::breakdown_to_json(b);
  j["battery_margin_J"] = m.vehicle.energy.e_max_j - b.energy_J;
  for (const auto& f : check_findings(m, path, b, names, holds_s)) problems.push_back(f.check + ": " + f.where);
  j["problems"] = problems;
  if (const auto o = closest_obstacle(m, path, b, holds_s)) {
    j["closest_obstacle"] = {{"id", o->id},
                             {"kind", o->building ? "building" : "tree"},
                             {"surface_distance_m", o->surface_m},
                             {"margin_beyond_r_plus_r_safe_m", o->margin_m},
                             {"leg", names.leg(o->segment, path.size())}};
  }
  return j;
}

// One per point of `o[key]`: numbers in `range`, or booleans.
std::vector<double> numbers_of(const nlohmann::json& o, const char* key, std::size_t points, const std::string& where,
                               const mission::Range& range) {
  const auto it = o.find(key);
  if (it == o.end() || !it->is_array() || it->size() != points)
    throw std::runtime_error(where + ": " + key + ": expected one number per waypoint (" + std::to_string(points) +
                             ")");
  std::vector<double> out;
  for (const auto& v : *it) {
    if (!v.is_number() || !range.contains(v.get<double>()))
      throw std::runtime_error(where + ": " + key + "[" + std::to_string(out.size()) + "]: expected a number in " +
                               io::number_text(range.lo) + " .. " + io::number_text(range.hi));
    out.push_back(v.get<double>());
  }
  return out;
}
std::vector<bool> flags_of(const nlohmann::json& o, const char* key, std::size_t points, const std::string& where) {
  const auto it = o.find(key);
  if (it == o.end() || !it->is_array() || it->size() != points)
    throw std::runtime_error(where + ": " + key + ": expected true or false per waypoint (" + std::to_string(points) +
                             ")");
  std::vector<bool> out;
  for (const auto& v : *it) {
    if (!v.is_boolean()) throw std::runtime_error(where + ": " + key + ": expected true or false per waypoint");
    out.push_back(v.get<bool>());
  }
  return out;
}

// A result.json of several legs: each sortie's file as ArduCopter flies it
// (its waypoints, at rest and holding where the file says), as `evaluate`
// scores that sortie's mission-N.waypoints, from the mission's start to its
// goal or back to the start.
ExitCode evaluate_sorties(const mission::Mission& m, const EvaluateArgs& args, const nlohmann::json& result) {
  const std::string file = io::printable(args.path);
  const auto& sorties = result["sorties"];
  if (!sorties.is_array() || sorties.empty() || sorties.size() > mission::limits::kMaxVisitPoints + 1)
    throw std::runtime_error(file + ": sorties: expected the list of a plan's sorties");
  nlohmann::json out{{"sorties", nlohmann::json::array()}};
  std::vector<std::string> problems, warnings;
  bool flyable = true;
  double energy = 0, time = 0;
  Path every_point;  // every sortie's waypoints: which visit points the plan visits
  for (std::size_t k = 0; k < sorties.size(); ++k) {
    const auto& o = sorties[k];
    const std::string where = file + ": sorties[" + std::to_string(k) + "]";
    if (!o.is_object() || !o.contains("waypoints_enu"))
      throw std::runtime_error(where +
                               ": no waypoints_enu (a result.json of an older uavplan): evaluate the "
                               "sortie's file, mission-N.waypoints, instead");
    // The path and its speeds read as a result.json of one leg is read.
    nlohmann::json part{{"waypoints_enu", o["waypoints_enu"]}};
    if (o.contains("commanded_speeds_mps")) part["speeds_mps"] = o["commanded_speeds_mps"];
    if (o.contains("energy_model")) part["energy_model"] = o["energy_model"];
    auto flown = io::parse_path_with_speeds(where, part.dump());
    if (m.vehicle.energy.model == mission::EnergyModelKind::paper) flown.speeds.clear();  // the cruise speed only
    const Path& path = flown.path;
    every_point.insert(every_point.end(), path.begin(), path.end());
    const auto holds = numbers_of(o, "holds_s", path.size(), where, mission::parameter("visit.hold_s").range);
    const auto stops = flags_of(o, "stops", path.size(), where);
    const bool home = (path.back() - m.start).norm() <= kEndToleranceM;
    if ((path.front() - m.start).norm() > kEndToleranceM || (!home && (path.back() - m.goal).norm() > kEndToleranceM))
      throw std::runtime_error(where + ": a sortie flies from the mission's start " +
                               mission::describe_position(m, m.start) + " to its goal or back to the start; this one " +
                               "flies from " + mission::describe_position(m, path.front()) + " to " +
                               mission::describe_position(m, path.back()));
    check_work(m, where, path);
    const mission::Mission flight = planning::leg_mission(m, path.front(), path.back());
    const cost::CostModel cost(flight, args.energy_ignored ? 0.0 : m.weights.energy);
    const auto b = cost::breakdown_with_stops(flight, cost, path, flown.speeds, stops, holds);
    const std::string name = sortie_file(k, sorties.size(), "waypoints");
    std::vector<std::string> found;
    nlohmann::json j = scored_json(flight, path, b, sortie_names(m, path, flown.speeds, name),
                                   cost::holds_with_stops(path, stops, holds), found);
    j["file"] = name;
    const auto said = flight_warnings(flight, path, b, false);
    j["warnings"] = said;
    for (const auto& p : found) problems.push_back("sortie " + std::to_string(k + 1) + ": " + p);
    for (const auto& w : said) warnings.push_back("sortie " + std::to_string(k + 1) + ": " + w);
    flyable = flyable && b.flyable;
    energy += b.energy_J;
    time += b.flight_time_s;
    out["sorties"].push_back(std::move(j));
  }
  if (!add_visit_coverage(m, every_point, true, out, problems, warnings)) flyable = false;  // the plan's every sortie
  out["flyable"] = flyable;
  out["energy_J"] = energy;
  out["flight_time_s"] = time;
  out["problems"] = problems;
  out["warnings"] = warnings;
  std::printf("%s\n", out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  for (const auto& p : problems) std::fprintf(stderr, "uavplan: not flyable: %s\n", io::printable(p).c_str());
  return flyable ? kSuccess : kNoFeasiblePath;
}

// Whether `text` is a result.json of several legs (it lists sorties).
std::optional<nlohmann::json> sorties_result(const std::string& file, const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '{') return std::nullopt;
  nlohmann::json j = io::parse_json(io::printable(file), text);
  if (!j.is_object() || !j.contains("sorties") || j.contains("waypoints_enu")) return std::nullopt;
  return j;
}

int run_evaluate(const EvaluateArgs& args) {
  return exit_code_of([&] {
    mission::Mission m = mission::load_mission_file(args.mission);
    std::vector<std::string> param_warnings;
    if (!args.params.empty()) {
      // The flight depends on the autopilot's parameters: score it for the ones given.
      const std::string text = mission::read_regular_file(args.params, mission::limits::kMaxMissionFileBytes);
      for (const auto& name : io::apply_arducopter_parameters(text, args.params, m.vehicle))
        if (const std::string meant = io::misspelt_parameter(name); !meant.empty())
          param_warnings.push_back(io::printable(args.params) + ": " + io::printable(name) +
                                   " is not a parameter the model reads: " + meant +
                                   " misspelt? (scored with the mission's " + meant + ")");
      mission::validate_mission(m, args.params);
      for (const auto& w : param_warnings) std::fprintf(stderr, "uavplan: warning: %s\n", w.c_str());
    }
    const std::string text =
        io::without_bom(mission::read_regular_file(args.path, mission::limits::kMaxMissionFileBytes));
    if (const auto sorties = sorties_result(args.path, text)) return evaluate_sorties(m, args, *sorties);
    const Flight f = read_any_path(m, args.path, text);
    const Path& path = f.flown.path;
    std::vector<std::string> scoring_warnings;
    const mission::Mission flight = scored_mission(m, f, scoring_warnings);
    check_ends(flight, args.path, f);
    check_work(flight, args.path, path);
    const cost::CostModel cost(flight, args.energy_ignored ? 0.0 : m.weights.energy);
    const auto b =
        f.vehicle ? cost::breakdown_with_stops(flight, cost, path, f.flown.speeds, f.vehicle->stop, f.vehicle->hold_s)
                  : cost.breakdown(path, f.flown.speeds);
    std::vector<std::string> problems;
    LegNames names;  // a vehicle file's legs by the rows the user edits
    if (f.vehicle) names.sources = f.vehicle->source;
    // The findings and the closest obstacle on the flight that was scored, stops and holds included.
    const std::vector<double> holds =
        f.vehicle ? cost::holds_with_stops(path, f.vehicle->stop, f.vehicle->hold_s) : std::vector<double>{};
    nlohmann::json j = scored_json(flight, path, b, names, holds, problems);
    auto warnings = flight_warnings(flight, path, b, false);  // a path given: no margin was planned
    warnings.insert(warnings.begin(), scoring_warnings.begin(), scoring_warnings.end());
    warnings.insert(warnings.end(), param_warnings.begin(), param_warnings.end());
    // What the flight was scored for: the vehicle must have them (a file's own, or the mission's).
    nlohmann::json parameters = nlohmann::json::object();
    for (const auto& p : io::arducopter_parameters(flight.vehicle)) parameters[p.name] = p.value;
    j["autopilot_parameters"] = parameters;
    // With `sorties: auto` a file may be one sortie of several; otherwise it is the whole mission.
    const bool whole = m.sorties != mission::Sorties::automatic && flight.goal == m.goal;
    const bool visited = add_visit_coverage(m, path, whole, j, problems, warnings);
    const bool flyable = b.flyable && (visited || !whole);
    j["flyable"] = flyable;
    j["problems"] = problems;
    if (flight.goal != m.goal)
      warnings.push_back("scored as a sortie that flies back to the start (the mission's goal ends another sortie)");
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
    return flyable ? kSuccess : kNoFeasiblePath;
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
                  "CSV of x,y,z lines (or x;y;z with decimal commas; ENU, start and goal included; a 4th column on "
                  "every row but the goal's: "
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
