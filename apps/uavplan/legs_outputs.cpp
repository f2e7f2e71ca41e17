// The outputs of a mission of several legs (issue 30): result.json; per
// sortie, when every sortie is flyable as the autopilot flies its file, the
// vehicle files (.waypoints, .plan), KML and GeoJSON; mission.param; the
// plots with every sortie and report.html; and the summary.
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "flight_report.hpp"
#include "legs_checks.hpp"
#include "legs_report.hpp"
#include "output_stage.hpp"
#include "plan_parts.hpp"
#include "plots.hpp"
#include "uavplan/io/autopilot_params.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/gis_layers.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/planning/mission_legs.hpp"

namespace uavplan::cli {

namespace {

std::vector<std::string> lines(const std::vector<CheckFinding>& findings) {
  std::vector<std::string> out;
  for (const auto& f : findings) out.push_back(f.check + ": " + f.where);
  return out;
}

nlohmann::json plan_to_json(const mission::Mission& m, const planning::MissionPlan& plan) {
  nlohmann::json j;
  j["mission"] = m.name;
  j["flyable"] = plan.flyable;
  j["J_total"] = plan.J_total;
  j["J_flown"] = plan.J_flown;
  j["length_m"] = plan.length_m;
  j["energy_J"] = plan.energy_J;
  j["flight_time_s"] = plan.flight_time_s;
  j["evaluations"] = plan.evaluations;
  j["wall_time_s"] = plan.wall_time_s;
  j["order"] = nlohmann::json::array();
  for (const std::size_t v : plan.order.visits) j["order"].push_back(planning::node_name(m, v));
  j["order_rule"] = mission::to_string(m.visits.order);
  j["order_exact"] = plan.order.exact;
  j["order_estimated_J"] = plan.order.cost;
  j["order_lower_bound_J"] = plan.order.lower_bound;
  j["round_trip"] = m.round_trip;
  j["legs"] = nlohmann::json::array();
  const auto nodes = planning::tour_nodes(m);
  for (std::size_t s = 0; s < plan.sorties.size(); ++s)
    for (std::size_t k = 0; k < plan.sorties[s].legs.size(); ++k) {
      const auto& leg = plan.legs[plan.sorties[s].legs[k]];
      const LegFindings found = leg_findings(m, plan, s, k);
      nlohmann::json l = io::plan_result_to_json(planning::leg_mission(m, nodes[leg.from], nodes[leg.to]), leg.result,
                                                 found.warnings, lines(found.problems));
      l["from"] = planning::node_name(m, leg.from);
      l["to"] = planning::node_name(m, leg.to);
      l["sortie"] = s + 1;
      j["legs"].push_back(std::move(l));
    }
  j["sorties"] = nlohmann::json::array();
  for (std::size_t s = 0; s < plan.sorties.size(); ++s) {
    const auto& sortie = plan.sorties[s];
    nlohmann::json o = io::breakdown_to_json(sortie.flight);
    const std::string file = sortie_file(s, plan.sorties.size(), "waypoints");
    o["file"] = file;
    o["problems"] = lines(sortie_findings(m, sortie, sortie_names(m, sortie.path, sortie.speeds, file)));
    // What the file flies, for `evaluate` of this result.json: its
    // waypoints, and where the vehicle is at rest and holds.
    o["waypoints_enu"] = nlohmann::json::array();
    for (const Vec3& p : sortie.path) o["waypoints_enu"].push_back({p.x(), p.y(), p.z()});
    o["commanded_speeds_mps"] = sortie.speeds;
    o["holds_s"] = sortie.holds_s;
    o["stops"] = sortie.stops;
    o["returns_to_start"] = sortie.returns_to_start;
    o["visit_miss_m"] = sortie.visit_miss_m;
    o["battery_left_J"] = m.vehicle.energy.e_max_j - sortie.flight.energy_J;
    j["sorties"].push_back(std::move(o));
  }
  return j;
}

// `unsafe`: the vehicle files --force-unsafe wrote for a plan that is not flyable.
void print_plan(const mission::Mission& m, const planning::MissionPlan& plan, const std::string& out,
                bool files_written, const std::vector<std::string>& unsafe) {
  std::printf("mission     %s: %zu points, order %s%s%s, %zu sortie(s)\n", io::printable(m.name).c_str(),
              m.visits.points.size(), mission::to_string(m.visits.order), plan.order.exact ? " (exact)" : "",
              m.round_trip ? ", round trip" : "", plan.sorties.size());
  if (!plan.order.exact && m.visits.order == mission::VisitOrder::best && plan.order.lower_bound > 0)
    std::printf("order       heuristic: at most %.1f %% above the best order's estimated J\n",
                100 * (plan.order.cost / plan.order.lower_bound - 1));
  const auto nodes = planning::tour_nodes(m);
  for (std::size_t s = 0; s < plan.sorties.size(); ++s) {
    const auto& sortie = plan.sorties[s];
    for (const std::size_t i : sortie.legs) {
      const auto& leg = plan.legs[i];
      const auto& c = leg.result.cost;
      std::printf("leg %-3zu     %s -> %s: %.2f m, %.1f s, %.0f J, J %.3f, %s\n", i + 1,
                  io::printable(planning::node_name(m, leg.from)).c_str(),
                  io::printable(planning::node_name(m, leg.to)).c_str(), c.length_m, c.flight_time_s, c.energy_J,
                  c.J_total, c.flyable ? "flyable" : "NOT flyable");
    }
    const auto& f = sortie.flight;
    std::printf("sortie %-3zu  %.2f m, %.1f s, %.0f J (%.1f %% of the battery), %s%s\n", s + 1, f.length_m,
                f.flight_time_s, f.energy_J, f.battery_percent,
                f.flyable ? "flyable as ArduCopter flies the file" : "NOT flyable as flown",
                f.within_battery ? "" : " (over the battery's reserve)");
  }
  // The legs' J as planned (what the order minimises) and the sorties as their files fly: two sets of
  // figures, each named (the legs' sum stood beside the sorties' length, time and energy).
  std::printf(
      "result      %s: J_total %.4f (the legs as planned); the sorties as flown: J %.4f, %.2f m, %.1f s, %.0f J; "
      "%zu evaluations in %.2f s\n",
      plan.flyable ? "flyable" : "NOT flyable", plan.J_total, plan.J_flown, plan.length_m, plan.flight_time_s,
      plan.energy_J, plan.evaluations, plan.wall_time_s);
  std::string unsafe_list;
  for (const auto& f : unsafe) unsafe_list += ", " + f;
  if (!unsafe.empty()) unsafe_list += " (NOT flyable, --force-unsafe: do not fly it)";
  std::printf("wrote       %s/result.json, report.html, plots%s\n", io::printable(out).c_str(),
              files_written     ? (plan.sorties.size() == 1
                                       ? ", mission.waypoints, mission.plan, mission.param, mission.kml, GeoJSON layers"
                                       : ", mission-N.waypoints, .plan, .kml and GeoJSON layers per sortie, mission.param")
              : !unsafe.empty() ? unsafe_list.c_str()
              : m.geo           ? " (no vehicle file: not flyable)"
                                : " (no vehicle file: an ENU mission without area.origin)");
}

// A sortie's GeoJSON layer under its own name: mission-path.geojson is
// mission-2-path.geojson for the second of several.
std::string sortie_layer(const std::string& name, std::size_t k, std::size_t sorties) {
  const std::string prefix = "mission-";
  if (sorties == 1 || name.rfind(prefix, 0) != 0) return name;
  return prefix + std::to_string(k + 1) + "-" + name.substr(prefix.size());
}

// The vehicle, GCS and GIS files of every sortie; their names in order.
// `unsafe` (--force-unsafe, a plan that is not flyable): the vehicle files
// alone, under names that say so, never the GCS or GIS formats.
std::vector<std::string> write_sortie_files(OutputStage& stage, const mission::Mission& m,
                                            const planning::MissionPlan& plan, bool unsafe) {
  std::vector<std::string> vehicle_files;
  const std::size_t count = plan.sorties.size();
  for (std::size_t s = 0; s < count; ++s) {
    const auto& sortie = plan.sorties[s];
    const mission::Mission flight = planning::leg_mission(m, sortie.path.front(), sortie.path.back());
    const io::WaypointFileOptions options{sortie.holds_s};
    vehicle_files.push_back(sortie_file(s, count, unsafe ? "UNSAFE-NOT-FLYABLE.waypoints" : "waypoints"));
    stage.write(vehicle_files.back(), io::to_qgc_wpl(flight, sortie.path, sortie.speeds, options));
    if (unsafe) continue;
    stage.write(sortie_file(s, count, "plan"),
                io::to_qgc_plan(flight, sortie.path, sortie.speeds, sortie.flight.leg_time_s, options));
    stage.write(sortie_file(s, count, "kml"), io::to_kml(flight, sortie.path));
    for (const auto& layer : io::to_geojson_layers(flight, sortie.path))
      stage.write(sortie_layer(layer.name, s, count), layer.text);
  }
  if (m.vehicle.autopilot == mission::Autopilot::arducopter)
    stage.write("mission.param", io::to_mission_planner_params(m));
  return vehicle_files;
}

// --json: the run, result.json's figures (every leg's and sortie's checks),
// the problems and warnings, one object.
// `result` is result.json's object and `warnings` mission_warnings(), both
// made once by the caller (each checks every leg again).
nlohmann::json legs_outcome_json(const PlanArgs& args, const mission::Mission& m, const nlohmann::json& result,
                                 const RunIdentity& id, const std::vector<std::string>& vehicle_files,
                                 const std::set<std::string>& files, const std::vector<PlotFailure>& plot_failures,
                                 const std::vector<MissionProblem>& problems,
                                 const std::vector<std::string>& warnings) {
  nlohmann::json j = run_json(args, m, id, files, plot_failures);
  j.update(result);
  j["algorithm"] = m.planner.algorithm;
  j["seed"] = m.planner.seed;
  j["energy_ignored"] = args.energy_ignored;
  j["vehicle_files"] = vehicle_files;
  nlohmann::json listed = nlohmann::json::array();
  for (const auto& p : problems)
    listed.push_back({{"check", p.check},
                      {"where", p.where},
                      {"sortie", p.sortie},
                      {"leg", p.leg ? nlohmann::json(*p.leg) : nlohmann::json(nullptr)},
                      {"text", p.text()}});
  j["problems"] = listed;
  j["warnings"] = warnings;
  return j;
}

}  // namespace

int write_legs_outputs(const PlanArgs& args, const mission::Mission& m, const planning::MissionPlan& plan,
                       const RunIdentity& id) {
  const bool vehicle_files = plan.flyable && m.geo.has_value();
  const bool unsafe_files = !plan.flyable && args.force_unsafe && m.geo.has_value();
  const auto problems = mission_problems(m, plan);
  const auto warnings = mission_warnings(m, plan);
  const nlohmann::json result = plan_to_json(m, plan);
  std::vector<std::string> problem_lines;
  for (const auto& p : problems) problem_lines.push_back(p.text());
  std::vector<PlotFailure> plot_failures;
  std::vector<std::string> written;
  std::set<std::string> files;
  try {
    OutputStage stage(args.out);
    stage.protect(run_inputs(args, m));
    stage.write("result.json", result.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    if (vehicle_files || unsafe_files) written = write_sortie_files(stage, m, plan, unsafe_files);
    std::vector<PlottedPath> plotted;
    for (std::size_t s = 0; s < plan.sorties.size(); ++s)
      plotted.push_back({"sortie " + std::to_string(s + 1), plan.sorties[s].path, plan.sorties[s].speeds,
                         plan.sorties[s].holds_s, s > 0});
    if (!plotted.empty()) plot_failures = write_path_plots(stage.dir(), m, plotted);
    files = stage.names();
    files.insert("report.html");
    stage.write("report.html", render_legs_report_html({m,
                                                        plan,
                                                        id,
                                                        args.energy_ignored,
                                                        written,
                                                        problem_lines,
                                                        {files.begin(), files.end()},
                                                        plot_failures,
                                                        stage.dir()}));
    stage.commit(owned_outputs());
    g_outputs_committed = true;
  } catch (const std::exception& e) {
    return outputs_not_written(e);
  }
  for (const auto& f : plot_failures)
    std::fprintf(stderr, "uavplan: no plot %s: %s\n", f.plot.c_str(), f.reason.c_str());
  int code = plot_failures.empty() ? kSuccess : kSystemError;
  if (!plan.flyable) {
    for (const auto& p : problem_lines) std::fprintf(stderr, "uavplan: not flyable: %s\n", p.c_str());
    if (unsafe_files)
      for (const auto& f : written)
        std::fprintf(stderr, "uavplan: wrote %s (--force-unsafe): NOT flyable, do not fly it\n", f.c_str());
    else if (m.geo)
      std::fprintf(stderr, "uavplan: no vehicle file written (--force-unsafe writes them under names that say so)\n");
    else
      std::fprintf(stderr, "uavplan: no vehicle file written\n");
    code = kNoFeasiblePath;
  }
  if (args.json) {
    print_json_outcome(legs_outcome_json(args, m, result, id, written, files, plot_failures, problems, warnings), code);
  } else {
    print_plan(m, plan, args.out, vehicle_files, unsafe_files ? written : std::vector<std::string>{});
    for (const auto& w : warnings) std::printf("warning     %s\n", w.c_str());
  }
  return code;
}

}  // namespace uavplan::cli
