// The outputs of a mission of several legs (issue 30): result.json; per
// sortie, when every sortie is flyable as the autopilot flies its file, the
// vehicle files (.waypoints, .plan), KML and GeoJSON; mission.param; the
// plots with every sortie and report.html; and the summary.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "flight_report.hpp"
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

// A leg's failed checks (each at its worst place) and its warnings, as the
// summary of a mission of one leg says them: checked in the leg's own
// mission, so its waypoints are named as they are in its file.
struct LegFindings {
  std::vector<std::string> problems, warnings;
};
LegFindings leg_findings(const mission::Mission& m, const planning::MissionPlan& plan, std::size_t i) {
  const auto nodes = planning::tour_nodes(m);
  const auto& leg = plan.legs[i];
  const mission::Mission lm = planning::leg_mission(m, nodes[leg.from], nodes[leg.to]);
  const Path& path = leg.result.path;
  const cost::CostBreakdown& c = leg.result.cost;
  return {flyability_problems(lm, path, c, plan_leg_names(lm, path, c)),
          flight_warnings(lm, path, c, planned_with_margin(lm, leg.result))};
}

std::string sortie_file(std::size_t k, std::size_t sorties, const char* ext) {
  return sorties == 1 ? std::string("mission.") + ext : "mission-" + std::to_string(k + 1) + "." + ext;
}

nlohmann::json plan_to_json(const mission::Mission& m, const planning::MissionPlan& plan) {
  nlohmann::json j;
  j["mission"] = m.name;
  j["flyable"] = plan.flyable;
  j["J_total"] = plan.J_total;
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
    for (const std::size_t i : plan.sorties[s].legs) {
      const auto& leg = plan.legs[i];
      const LegFindings found = leg_findings(m, plan, i);
      nlohmann::json l = io::plan_result_to_json(planning::leg_mission(m, nodes[leg.from], nodes[leg.to]), leg.result,
                                                 found.warnings, found.problems);
      l["from"] = planning::node_name(m, leg.from);
      l["to"] = planning::node_name(m, leg.to);
      l["sortie"] = s + 1;
      j["legs"].push_back(std::move(l));
    }
  j["sorties"] = nlohmann::json::array();
  for (std::size_t s = 0; s < plan.sorties.size(); ++s) {
    const auto& sortie = plan.sorties[s];
    nlohmann::json o = io::breakdown_to_json(sortie.flight);
    o["file"] = sortie_file(s, plan.sorties.size(), "waypoints");
    o["returns_to_start"] = sortie.returns_to_start;
    o["visit_miss_m"] = sortie.visit_miss_m;
    o["battery_left_J"] = m.vehicle.energy.e_max_j - sortie.flight.energy_J;
    j["sorties"].push_back(std::move(o));
  }
  return j;
}

void print_plan(const mission::Mission& m, const planning::MissionPlan& plan, const std::string& out,
                bool files_written) {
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
  std::printf("result      %s: J_total %.4f, %.2f m, %.1f s, %.0f J, %zu evaluations in %.2f s\n",
              plan.flyable ? "flyable" : "NOT flyable", plan.J_total, plan.length_m, plan.flight_time_s, plan.energy_J,
              plan.evaluations, plan.wall_time_s);
  std::printf("wrote       %s/result.json, report.html, plots%s\n", io::printable(out).c_str(),
              files_written ? (plan.sorties.size() == 1
                                   ? ", mission.waypoints, mission.plan, mission.param, mission.kml, GeoJSON layers"
                                   : ", mission-N.waypoints, .plan, .kml and GeoJSON layers per sortie, mission.param")
              : m.geo       ? " (no vehicle file: not flyable)"
                            : " (no vehicle file: an ENU mission without area.origin)");
}

// Why the mission is not flyable, each as the terminal says it.
std::vector<std::string> problems_of(const mission::Mission& m, const planning::MissionPlan& plan) {
  std::vector<std::string> out;
  char line[300];
  for (std::size_t i = 0; i < plan.legs.size(); ++i)
    if (!plan.legs[i].result.cost.flyable) {
      std::snprintf(line, sizeof line, "leg %zu (%s -> %s)", i + 1,
                    io::printable(planning::node_name(m, plan.legs[i].from)).c_str(),
                    io::printable(planning::node_name(m, plan.legs[i].to)).c_str());
      const auto found = leg_findings(m, plan, i).problems;
      if (found.empty()) out.emplace_back(line);
      for (const auto& f : found) out.push_back(std::string(line) + ": " + f);
    }
  for (std::size_t s = 0; s < plan.sorties.size(); ++s) {
    const auto& sortie = plan.sorties[s];
    if (!sortie.flight.flyable) {
      std::snprintf(line, sizeof line, "sortie %zu: not flyable as flown", s + 1);
      out.emplace_back(line);
    }
    if (!sortie.flight.within_battery) {
      std::snprintf(line, sizeof line, "sortie %zu needs %.0f J, over the battery's reserve%s", s + 1,
                    sortie.flight.energy_J,
                    m.sorties == mission::Sorties::automatic ? "" : " (sorties: auto splits it)");
      out.emplace_back(line);
    }
    for (const double miss : sortie.visit_miss_m)
      if (miss > 0.5) {
        std::snprintf(line, sizeof line, "sortie %zu passes a visit point %.2f m off", s + 1, miss);
        out.emplace_back(line);
      }
  }
  return out;
}

// A sortie's GeoJSON layer under its own name: mission-path.geojson is
// mission-2-path.geojson for the second of several.
std::string sortie_layer(const std::string& name, std::size_t k, std::size_t sorties) {
  const std::string prefix = "mission-";
  if (sorties == 1 || name.rfind(prefix, 0) != 0) return name;
  return prefix + std::to_string(k + 1) + "-" + name.substr(prefix.size());
}

// The vehicle, GCS and GIS files of every sortie; their names in order.
std::vector<std::string> write_sortie_files(OutputStage& stage, const mission::Mission& m,
                                            const planning::MissionPlan& plan) {
  std::vector<std::string> vehicle_files;
  const std::size_t count = plan.sorties.size();
  for (std::size_t s = 0; s < count; ++s) {
    const auto& sortie = plan.sorties[s];
    const mission::Mission flight = planning::leg_mission(m, sortie.path.front(), sortie.path.back());
    const io::WaypointFileOptions options{sortie.holds_s};
    vehicle_files.push_back(sortie_file(s, count, "waypoints"));
    stage.write(vehicle_files.back(), io::to_qgc_wpl(flight, sortie.path, sortie.speeds, options));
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

}  // namespace

int write_legs_outputs(const PlanArgs& args, const mission::Mission& m, const planning::MissionPlan& plan,
                       const RunIdentity& id) {
  const bool vehicle_files = plan.flyable && m.geo.has_value();
  const auto problems = problems_of(m, plan);
  std::vector<PlotFailure> plot_failures;
  try {
    OutputStage stage(args.out);
    stage.protect(run_inputs(args, m));
    stage.write("result.json",
                plan_to_json(m, plan).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    std::vector<std::string> written;
    if (vehicle_files) written = write_sortie_files(stage, m, plan);
    std::vector<PlottedPath> plotted;
    for (std::size_t s = 0; s < plan.sorties.size(); ++s)
      plotted.push_back({"sortie " + std::to_string(s + 1), plan.sorties[s].path, plan.sorties[s].speeds});
    if (!plotted.empty()) plot_failures = write_path_plots(stage.dir(), m, plotted);
    auto files = stage.names();
    files.insert("report.html");
    stage.write("report.html", render_legs_report_html({m,
                                                        plan,
                                                        id,
                                                        args.energy_ignored,
                                                        written,
                                                        problems,
                                                        {files.begin(), files.end()},
                                                        plot_failures,
                                                        stage.dir()}));
    stage.commit(owned_outputs());
    g_outputs_committed = true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavplan: %s\n", io::printable(e.what()).c_str());
    return kBadInput;
  }
  print_plan(m, plan, args.out, vehicle_files);
  for (std::size_t i = 0; i < plan.legs.size(); ++i)
    for (const auto& w : leg_findings(m, plan, i).warnings)
      std::printf("warning     leg %zu (%s -> %s): %s\n", i + 1,
                  io::printable(planning::node_name(m, plan.legs[i].from)).c_str(),
                  io::printable(planning::node_name(m, plan.legs[i].to)).c_str(), w.c_str());
  for (const auto& f : plot_failures)
    std::fprintf(stderr, "uavplan: no plot %s: %s\n", f.plot.c_str(), f.reason.c_str());
  if (!plan.flyable) {
    for (const auto& p : problems) std::fprintf(stderr, "uavplan: not flyable: %s\n", p.c_str());
    std::fprintf(stderr, "uavplan: no vehicle file written\n");
    return kNoFeasiblePath;
  }
  return plot_failures.empty() ? kSuccess : kSystemError;
}

}  // namespace uavplan::cli
