// The summary a plan prints and the files it writes, all at once.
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
#include "uavplan/io/autopilot_params.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/gis_layers.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/energy_optimum.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/planning/selection.hpp"
#include "uavplan/planning/speed_choice.hpp"
#include "uavplan/planning/waypoint_acceptance.hpp"
#include "waypoint_table.hpp"

namespace uavplan::cli {

bool g_json_printed = false;
bool g_outputs_committed = false;
bool g_outputs_refused = false;

int outputs_not_written(const std::exception& e) {
  g_outputs_refused = dynamic_cast<const OutFolderRefused*>(&e) != nullptr;
  std::fprintf(stderr, "uavplan: %s\n", io::printable(e.what()).c_str());
  return kBadInput;
}

namespace {

// "8", or "auto: 12" for `waypoints: auto` (the count the routes gave).
// "10 waypoints searched, 2 flown" where the result has fewer than the
// search (merged, or dropped by prune_waypoints): the report and the files
// hold the flown ones (a newcomer read "10" against the report's 2).
std::string waypoint_count_text(const mission::Mission& m, const planning::PlanResult& r) {
  const std::size_t flown = r.path.size() >= 2 ? r.path.size() - 2 : 0;
  if (m.planner.waypoints <= 0) return "auto: " + std::to_string(flown) + " waypoints";
  const auto searched = static_cast<std::size_t>(m.planner.waypoints);
  return std::to_string(searched) + " waypoints" +
         (flown < searched ? " searched, " + std::to_string(flown) + " flown" : "");
}

// " (init_line=0.1, seed_routes=0.1)" or "".
std::string params_text(const std::map<std::string, double>& params) {
  std::string out;
  for (const auto& [k, v] : params) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", v);
    out += (out.empty() ? " (" : ", ") + k + "=" + value;
  }
  return out.empty() ? out : out + ")";
}

void print_summary(const mission::Mission& m, const planning::PlanResult& r, const std::string& out_dir,
                   const std::optional<std::string>& vehicle_file) {
  const auto& c = r.cost;
  std::string name = m.name.substr(0, 200);
  for (char& ch : name)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';  // no terminal control from a file
  std::printf("mission     %s\n", name.c_str());
  for (const auto& note : m.notes) std::printf("note        %s\n", io::printable(note).c_str());
  if (planning::is_sampling_planner(r.algorithm))
    std::printf("planner     %s (OMPL), first solution after %.3f s, seed %llu%s\n", r.algorithm.c_str(),
                r.time_to_first_solution_s, static_cast<unsigned long long>(r.seed),
                r.energy_ignored ? ", scored energy-ignored" : "");
  else if (r.algorithm == "optimum")
    std::printf("planner     optimum (tangent visibility graph), energy ignored\n");
  else
    std::printf("planner     %s%s%s, %d island(s) x %d particles x %d iterations, %s, seed %llu%s\n",
                m.planner.preset.empty() ? "" : ("preset " + m.planner.preset + ": ").c_str(), r.algorithm.c_str(),
                params_text(m.planner.params).c_str(), r.islands, m.planner.particles, m.planner.iterations,
                waypoint_count_text(m, r).c_str(), static_cast<unsigned long long>(r.seed),
                r.energy_ignored ? ", energy ignored" : "");
  std::printf("result      %s: %s, %s, %s, %s, %s, %s, %s (stop: %s)\n", c.flyable ? "flyable" : "NOT FLYABLE",
              c.feasible ? "feasible" : "NOT feasible", c.collision_free ? "collision-free" : "COLLIDES",
              c.above_terrain ? "above terrain" : "BELOW TERRAIN", c.within_band ? "within band" : "OUT OF BAND",
              c.inside_area ? "inside area" : "OUTSIDE AREA", c.within_limits ? "within limits" : "OVER THE LIMITS",
              c.within_battery ? "within battery" : "OVER THE BATTERY", optim::to_string(r.stop));
  const auto figure = [](double v, const char* fmt) {
    char text[48];
    std::snprintf(text, sizeof text, fmt, v);
    return std::isfinite(v) ? std::string(text) : std::string("-");
  };
  // The energy term as the cost model adds it (and report.html shows it):
  // J_total less the others was inf - inf, "-nan", when J_task is infinite.
  const double energy_term = (r.energy_ignored ? 0.0 : m.weights.energy) * c.J_energy;
  std::printf("J_total     %.4f  (range %.3f + safe %.3f + task %.3f + area %.3f + energy %s)\n", c.J_total, c.J_range,
              c.J_safe, c.J_task, c.J_area, figure(energy_term, "%.3f").c_str());
  std::printf("length      %s, flight time %s, energy %s J (%s %% of the battery), min clearance %s\n",
              length_as_flown(r.path, c.length_m).c_str(), figure(c.flight_time_s, "%.1f s").c_str(),
              figure(c.energy_J, "%.0f").c_str(), figure(c.battery_percent, "%.2f").c_str(),
              clearance_margin_text(m, c.min_clearance_m).c_str());
  const auto signoff = io::sign_off_figures(m, c);
  std::printf("flight      %s s in all: %s\n", figure(signoff.total_time_s, "%.1f").c_str(),
              signoff.time_includes.c_str());
  std::printf("battery     %s %% left on landing (the path %s J, TAKEOFF and LAND %s J); the reserve is %s %%\n",
              figure(signoff.battery_left_percent, "%.1f").c_str(), figure(c.energy_J, "%.0f").c_str(),
              figure(signoff.takeoff_landing_J, "%.0f").c_str(),
              figure(100 * m.vehicle.energy.reserve, "%.0f").c_str());
  std::printf("wind        %s\n", signoff.wind.c_str());
  std::printf("search      %zu evaluations in %.3f s\n", r.evaluations, r.wall_time_s);
  const std::string vehicle = vehicle_file
                                  ? ", " + io::printable(out_dir) + "/" + *vehicle_file +
                                        (r.cost.flyable ? " (and mission.plan, mission.kml, mission-*.geojson)" : "")
                              : m.geo ? " (no vehicle file: the path is not flyable)"
                                      : " (no vehicle file: an ENU mission without area.origin)";
  std::printf("wrote       %s/result.json%s\n", io::printable(out_dir).c_str(), vehicle.c_str());
  if (c.autopilot == mission::Autopilot::arducopter) {
    std::string params;
    for (const auto& p : io::arducopter_parameters(m.vehicle)) params += " " + p.name + "=" + io::number_text(p.value);
    std::printf("vehicle     timed and checked as ArduCopter 4.x flies the file with%s%s\n", params.c_str(),
                vehicle_file ? ": set them on the vehicle first (mission.param)" : "");
  }
}

}  // namespace

// For a plan flown at one fixed speed (the momentum model, no speed range):
// what the best single speed would save, e.g. "at 12.5 m/s this path would
// use 57 % less energy". Nothing when the planner chose the speeds.
//
// Advice is only given at a speed the vehicle can stop from within the
// margin the path keeps beyond r + r_safe, braking at WPNAV_ACCEL
// (v = sqrt(2 a d)), and at which the path, as flown, still passes every
// check: 12.5 m/s advised at 2 m among trees is advice no one flies (issue 31).
std::optional<std::string> best_speed_line(const mission::Mission& m, const planning::PlanResult& r) {
  if (m.vehicle.speed_range || r.path.size() < 2 || m.vehicle.energy.model != mission::EnergyModelKind::momentum)
    return std::nullopt;
  const cost::CostModel cost(m);
  const auto best = planning::best_single_speed(cost, r.path);
  if (!best || !(r.cost.energy_J > 0)) return std::nullopt;
  const double margin_m = r.cost.min_clearance_m;
  const double stop_mps = std::sqrt(2 * m.vehicle.accel_max_mps2 * std::max(0.0, margin_m));
  const bool capped = best->speed_mps > stop_mps;
  const double speed = capped ? std::floor(stop_mps * 10) / 10 : best->speed_mps;
  const auto flown = cost.breakdown(r.path, std::vector<double>(r.path.size() - 1, speed));
  if (!flown.flyable) return std::nullopt;
  const double saving = 100 * (1 - flown.energy_J / r.cost.energy_J);
  if (saving < 0.5) return std::nullopt;
  char text[320];
  const std::string why = capped
                              ? " (the fastest it stops from within the " +
                                    io::number_text(std::round(margin_m * 10) / 10) + " m it keeps beyond r + r_safe)"
                              : "";
  std::snprintf(text, sizeof text,
                m.vehicle.autopilot == mission::Autopilot::arducopter
                    ? "flown at %.1f m/s; commanded %.1f m/s%s this path would use %.0f %% less energy as ArduCopter "
                      "flies it (vehicle.speed_range_mps lets the planner choose)"
                    : "flown at %.1f m/s; at %.1f m/s%s this path would use %.0f %% less energy "
                      "(vehicle.speed_range_mps lets the planner choose)",
                m.vehicle.cruise_speed_mps, speed, why.c_str(), saving);
  return std::string(text);
}

namespace {

// The plan, its energy-ignored twin and each OMPL planner (in the world and
// with the plan's margin), a row each, as `uavplan plan --compare` prints
// them.
void print_comparison(const mission::Mission& m, const planning::Comparison& c) {
  std::vector<std::pair<std::string, const planning::PlanResult*>> sides{{c.planned.algorithm, &c.planned}};
  if (c.energy_ignored) sides.emplace_back("energy-ignored", &*c.energy_ignored);
  // A name a word: "bitstar +1.0m", in the trees widened by the plan's margin.
  char margin[32];
  std::snprintf(margin, sizeof margin, " +%.1fm", c.margin_m);
  for (const auto& b : c.baselines) {
    sides.emplace_back(b.world.algorithm, &b.world);
    if (b.with_margin) sides.emplace_back(b.world.algorithm + margin, &*b.with_margin);
  }
  // A side with no path (the planner found none) has no figures: "-", not NaN.
  const auto fixed = [](double v, int digits) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", digits, v);
    return std::isfinite(v) ? std::string(text) : std::string("-");
  };
  const auto yes = [](bool v) { return v ? "yes" : "NO"; };
  std::printf("\ncomparison  OMPL planners with a %.3f s budget each, seed %llu", c.budget_s,
              static_cast<unsigned long long>(c.planned.seed));
  if (c.margin_m > 0) std::printf("; +%.1fm: in the trees widened by the plan's margin", c.margin_m);
  std::printf("\n  %-22s %9s %8s %8s %8s %7s %8s %9s %7s %6s %7s\n", "side", "J_total", "length_m", "energy_J",
              "flight_s", "flyable", "feasible", "coll_free", "clear_m", "time_s", "first_s");
  for (const auto& [name, r] : sides)
    std::printf("  %-22s %9s %8s %8s %8s %7s %8s %9s %7s %6s %7s\n", name.c_str(), fixed(r->cost.J_total, 4).c_str(),
                fixed(r->cost.length_m, 2).c_str(), fixed(r->cost.energy_J, 0).c_str(),
                fixed(r->cost.flight_time_s, 1).c_str(), yes(r->cost.flyable), yes(r->cost.feasible),
                yes(r->cost.collision_free), fixed(r->cost.min_clearance_m, 2).c_str(),
                fixed(r->wall_time_s, 3).c_str(),
                r->time_to_first_solution_s >= 0 ? fixed(r->time_to_first_solution_s, 4).c_str() : "-");
  if (c.energy_ignored) {
    const double saving = planning::energy_saving_percent(c);
    std::printf("energy      the plan uses %.2f %% %s energy than the energy-ignored plan\n", std::abs(saving),
                saving >= 0 ? "less" : "more");
  }
  std::printf(
      "            (J_total: the cost model %s; clear_m: the closest pass beyond r + r_safe, in the real "
      "world)\n",
      c.planned.energy_ignored ? "with p_energy = 0, as planned" : "in full, energy term included");
  if (const auto note = planning::clearance_note(m, c)) std::printf("clearance   %s\n", note->c_str());
}

}  // namespace

// The files `plan` owns in its out folder: each plan removes the ones it
// does not write again, and nothing else.
const std::set<std::string> kOwnedOutputs = [] {
  std::set<std::string> owned{"result.json",
                              "comparison.json",
                              "mission.waypoints",
                              "mission.UNSAFE-NOT-FLYABLE.waypoints",
                              "mission.param",
                              "mission.plan",
                              "mission.kml",
                              "report.html",
                              "mission-field.geojson",
                              "mission-trees.geojson",
                              "mission-path.geojson",
                              "mission-waypoints.geojson",
                              "mission-buildings.geojson",
                              "mission-no-fly.geojson",
                              "top-view.png",
                              "top-view.svg",
                              "altitude.png",
                              "altitude.svg",
                              "power.png",
                              "power.svg"};
  // A mission of several legs: a file per sortie (plan_legs.cpp).
  for (std::size_t k = 1; k <= mission::limits::kMaxVisitPoints + 1; ++k) {
    const std::string sortie = "mission-" + std::to_string(k);
    for (const char* ext : {".waypoints", ".plan", ".kml", "-field.geojson", "-trees.geojson", "-path.geojson",
                            "-waypoints.geojson", "-buildings.geojson", "-no-fly.geojson"})
      owned.insert(sortie + ext);
  }
  return owned;
}();

const std::set<std::string>& owned_outputs() { return kOwnedOutputs; }

std::vector<std::string> run_inputs(const PlanArgs& args, const mission::Mission& m) {
  std::vector<std::string> inputs{args.mission};
  inputs.insert(inputs.end(), m.input_files.begin(), m.input_files.end());
  return inputs;
}

namespace {

// What the text summary prints after the files are in place.
void print_outcome(const PlanArgs& args, const mission::Mission& m, const planning::PlanResult& result,
                   const std::optional<std::string>& vehicle_file, int merged, const std::vector<std::string>& problems,
                   const std::optional<planning::Comparison>& comparison, const std::vector<PlotFailure>& plot_failures,
                   const std::vector<std::string>& warnings, const std::optional<std::string>& clearance) {
  print_summary(m, result, args.out, vehicle_file);
  if (clearance) std::printf("closest     %s\n", io::printable(*clearance).c_str());
  if (const auto line = best_speed_line(m, result)) std::printf("speed       %s\n", line->c_str());
  if (merged > 0)
    std::printf("merged      %d waypoint(s) inside vehicle.acceptance_radius_m (%.2f m) of their neighbour\n", merged,
                m.vehicle.acceptance_radius_m);
  for (const auto& w : warnings) std::printf("warning     %s\n", w.c_str());
  for (const auto& p : problems) std::printf("NOT FLYABLE %s\n", p.c_str());
  if (comparison) {
    print_comparison(m, *comparison);
    std::printf("wrote       %s/comparison.json\n", io::printable(args.out).c_str());
  }
  for (const auto& f : plot_failures) std::printf("PLOT FAILED %s: %s\n", f.plot.c_str(), f.reason.c_str());
  if (plot_failures.size() < std::size(kPathPlotNames))
    std::printf("plots       %s/top-view, altitude, power (.png, .svg)\n", io::printable(args.out).c_str());
  std::printf("report      %s/report.html (summary, checks, plots, files: read it before you fly)\n",
              io::printable(args.out).c_str());
}

// result.json's closest obstacle, in the one clearance vocabulary.
nlohmann::json closest_json(nlohmann::json j, const std::optional<ClosestObstacle>& o,
                            const std::optional<std::string>& text) {
  if (!o) return j;
  j["closest_obstacle"] = {{"id", o->id},
                           {"kind", o->building ? "building" : "tree"},
                           {"surface_distance_m", o->surface_m},
                           {"margin_beyond_r_plus_r_safe_m", o->margin_m},
                           {"text", text.value_or("")}};
  return j;
}

// The summary for --json: one object on stdout, for scripts.
nlohmann::json outcome_json(const PlanArgs& args, const mission::Mission& m, const planning::PlanResult& result,
                            const RunIdentity& id, const std::optional<std::string>& vehicle_file, int merged,
                            const std::vector<CheckFinding>& findings, const std::set<std::string>& files,
                            const std::vector<PlotFailure>& plot_failures,
                            const std::optional<planning::Comparison>& comparison,
                            const std::vector<std::string>& warnings) {
  nlohmann::json j = run_json(args, m, id, files, plot_failures);
  j["algorithm"] = result.algorithm;
  j["seed"] = result.seed;
  j["energy_ignored"] = result.energy_ignored;
  j["cost"] = io::breakdown_to_json(result.cost);
  j["flyable"] = result.cost.flyable;
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& f : findings) problems.push_back({{"check", f.check}, {"where", f.where}});
  j["problems"] = problems;
  j["warnings"] = warnings;
  j["merged_waypoints"] = merged;
  j["vehicle_file"] = vehicle_file ? nlohmann::json(*vehicle_file) : nlohmann::json(nullptr);
  // As a mission of several legs lists its sorties' files: one script reads both.
  j["vehicle_files"] = vehicle_file ? nlohmann::json::array({*vehicle_file}) : nlohmann::json::array();
  if (comparison) j["comparison"] = planning::comparison_to_json(m, *comparison);
  return j;
}

}  // namespace

nlohmann::json run_json(const PlanArgs& args, const mission::Mission& m, const RunIdentity& id,
                        const std::set<std::string>& files, const std::vector<PlotFailure>& plot_failures) {
  nlohmann::json j;
  j["uavplan"] = id.version;
  j["mission"] = m.name;
  j["mission_file"] = io::printable(id.mission_file);  // paths need not be UTF-8: escaped, as on the terminal
  j["mission_sha256"] = id.mission_sha256;
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& [file, hash] : id.inputs_sha256) inputs[io::printable(file)] = hash;
  j["inputs_sha256"] = inputs;
  j["planned_by"] = id.planned_by;
  j["out"] = io::printable(args.out);
  j["preset"] = m.planner.preset.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.planner.preset);
  j["params"] = m.planner.params;
  j["notes"] = m.notes;  // what the loader said of the inputs, as the summary prints it
  j["files"] = files;
  nlohmann::json failed = nlohmann::json::array();
  for (const auto& f : plot_failures) failed.push_back({{"plot", f.plot}, {"reason", f.reason}});
  j["plots_failed"] = failed;
  return j;
}

void print_json_outcome(nlohmann::json j, int code) {
  j["exit_code"] = code;
  j["outputs_written"] = true;
  std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  g_json_printed = true;
}

// Writes result.json, the vehicle file (only for a flyable path, unless
// --force-unsafe), the GCS and GIS formats (flyable only), comparison.json,
// the plots and report.html, all at once (OutputStage). A plot that fails is
// said in the summary and the report, and the exit code is 4 (the other
// files are written).
int write_plan_outputs(const PlanArgs& args, const mission::Mission& m, planning::PlanResult& result,
                       std::optional<planning::Comparison>& comparison, int comparison_failed, const RunIdentity& id) {
  // The planner scored the path as flown (waypoints inside the acceptance
  // radius merged); a path from the services is merged again here, where it
  // lands, and every check runs again on what is left.
  auto accepted = planning::merge_within_acceptance(result.path, m.vehicle.acceptance_radius_m);
  if (accepted.merged > 0) {
    result.path = std::move(accepted.path);
    const cost::CostModel cost(m, result.energy_ignored ? 0.0 : m.weights.energy);
    result.speeds = planning::optimise_speeds(cost, result.path);
    result.cost = cost.breakdown(result.path, result.speeds);
    result.merged_waypoints += accepted.merged;
    if (comparison) comparison->planned = result;  // compare what is flown
  }
  const int merged = result.merged_waypoints;
  const bool flyable = result.cost.flyable;
  // Checked once, for the summary, result's report and --json alike.
  // Items name the vehicle file written: none for a path that is not
  // flyable, unless --force-unsafe writes it under its own name.
  LegNames legs = plan_leg_names(m, result.path, result.cost);
  if (!flyable && !args.force_unsafe) legs.items.clear();
  if (!flyable && args.force_unsafe) legs.file = "mission.UNSAFE-NOT-FLYABLE.waypoints";
  const auto findings = check_findings(m, result.path, result.cost, legs);
  std::vector<std::string> problems;
  for (const auto& f : findings) problems.push_back(f.check + ": " + f.where);
  const auto warnings = flight_warnings(m, result.path, result.cost, planned_with_margin(m, result));
  const auto closest = closest_obstacle(m, result.path, result.cost);
  const std::optional<std::string> clearance =
      closest ? std::optional(clearance_text(m, *closest, legs, result.path.size())) : std::nullopt;
  std::optional<std::string> vehicle_file;
  if (m.geo && (flyable || args.force_unsafe))
    vehicle_file = flyable ? "mission.waypoints" : "mission.UNSAFE-NOT-FLYABLE.waypoints";
  std::vector<PlotFailure> plot_failures;
  std::set<std::string> files;
  try {
    OutputStage stage(args.out);
    stage.protect(run_inputs(args, m));
    stage.write("result.json", closest_json(io::plan_result_to_json(m, result, warnings, problems), closest, clearance)
                                       .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
                                   "\n");
    if (vehicle_file) {
      stage.write(*vehicle_file, io::to_qgc_wpl(m, result.path, result.cost.speeds_mps));
      // The plan is right only for the parameters it assumed: they go with it.
      if (m.vehicle.autopilot == mission::Autopilot::arducopter)
        stage.write("mission.param", io::to_mission_planner_params(m));
    }
    if (vehicle_file && flyable) {  // the GCS and GIS formats, for a flyable plan only
      stage.write("mission.plan", io::to_qgc_plan(m, result.path, result.cost.speeds_mps, result.cost.leg_time_s));
      stage.write("mission.kml", io::to_kml(m, result.path));
      for (const auto& layer : io::to_geojson_layers(m, result.path)) stage.write(layer.name, layer.text);
    }
    if (comparison)
      stage.write(
          "comparison.json",
          planning::comparison_to_json(m, *comparison).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
              "\n");
    const std::string plan_label =
        result.algorithm.empty() ? "planned path" : "planned path (" + result.algorithm + ")";
    std::vector<PlottedPath> plotted{{plan_label, result.path, result.speeds, {}}};
    if (comparison && comparison->energy_ignored)
      plotted.push_back({"energy-ignored", comparison->energy_ignored->path, comparison->energy_ignored->speeds, {}});
    if (comparison)  // a legend entry alone where RRT* found no path
      plotted.push_back({planning::baseline_found(*comparison) ? "rrtstar (same wall time)" : "rrtstar: no path",
                         comparison->rrtstar().path,
                         comparison->rrtstar().speeds,
                         {}});
    plot_failures = write_path_plots(stage.dir(), m, plotted);
    files = stage.names();
    files.insert("report.html");
    stage.write("report.html", render_report_html({m,
                                                   result,
                                                   id,
                                                   findings,
                                                   warnings,
                                                   {files.begin(), files.end()},
                                                   plot_failures,
                                                   stage.dir(),
                                                   vehicle_file,
                                                   merged,
                                                   best_speed_line(m, result),
                                                   clearance,
                                                   comparison ? &*comparison : nullptr}));
    stage.commit(kOwnedOutputs);
    g_outputs_committed = true;
  } catch (const std::exception& e) {
    return outputs_not_written(e);
  }
  for (const auto& p : problems) std::fprintf(stderr, "uavplan: not flyable: %s\n", p.c_str());
  // In process or through the comparator alike: the plan stands, but a
  // comparison with nothing on one side must not pass for one.
  if (comparison)
    if (const auto none = planning::unfound_note(*comparison))
      std::fprintf(stderr, "uavplan: comparison: %s; the plan stands\n", none->c_str());
  if (!flyable && m.geo && !args.force_unsafe)
    std::fprintf(stderr, "uavplan: no vehicle file written (--force-unsafe writes one under a name that says so)\n");
  for (const auto& f : plot_failures)
    std::fprintf(stderr, "uavplan: no plot %s: %s\n", f.plot.c_str(), f.reason.c_str());
  int code = flyable ? kSuccess : kNoFeasiblePath;
  if (code == kSuccess && comparison_failed != kSuccess) code = comparison_failed;
  if (code == kSuccess && !plot_failures.empty()) code = kSystemError;
  if (args.json) {
    print_json_outcome(
        outcome_json(args, m, result, id, vehicle_file, merged, findings, files, plot_failures, comparison, warnings),
        code);
  } else {
    print_outcome(args, m, result, vehicle_file, merged, problems, comparison, plot_failures, warnings, clearance);
  }
  return code;
}

}  // namespace uavplan::cli
