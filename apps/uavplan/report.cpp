#include "report.hpp"
#include "uavplan/io/printable.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "flight_report.hpp"
#include "report_comparison.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/optim/termination.hpp"
#include "waypoint_table.hpp"

namespace uavplan::cli {

std::string report_fixed(double v, const char* fmt) {
  if (!std::isfinite(v)) return "-";
  char text[96];
  std::snprintf(text, sizeof text, fmt, v);
  return text;
}

std::string report_row(const std::string& name, const std::string& value) {
  return "<tr><th>" + name + "</th><td>" + value + "</td></tr>\n";
}

std::string input_rows(const RunIdentity& id) {
  std::string rows;
  for (const auto& [file, hash] : id.inputs_sha256)
    rows += report_row("input file", "<code>" + io::xml_escape(io::printable(file)) +
                                         "</code> SHA-256 <code class=\"hash\">" + io::xml_escape(hash) + "</code>");
  return rows;
}

namespace {

using io::xml_escape;

std::string fixed(double v, const char* fmt) { return report_fixed(v, fmt); }
std::string row(const std::string& name, const std::string& value) { return report_row(name, value); }

}  // namespace

// An SVG written by gnuplot, inlined (it is ours, but is escaped nowhere
// else: only its <svg> element on is kept, and no <script> can be in it).
std::string inline_svg(const std::string& file) {
  std::ifstream in(file);
  if (!in) return "";
  std::stringstream text;
  text << in.rdbuf();
  const std::string svg = text.str();
  const auto at = svg.find("<svg");
  if (at == std::string::npos || svg.find("<script") != std::string::npos) return "";
  return svg.substr(at);
}

namespace {

std::string params_text(const std::map<std::string, double>& params) {
  std::string out;
  for (const auto& [k, v] : params) out += (out.empty() ? "" : ", ") + k + "=" + fixed(v, "%g");
  return out.empty() ? "none" : out;
}

std::string identity_table(const ReportInputs& in) {
  const auto& m = in.mission;
  const auto& r = in.result;
  const auto& id = in.identity;
  const auto& s = m.planner;
  std::ostringstream h;
  h << "<table class=\"kv\">\n"
    << row("program", xml_escape(id.version)) << row("generated", xml_escape(id.generated_utc) + " (UTC)")
    << row("mission file", "<code>" + xml_escape(io::printable(id.mission_file)) + "</code>")
    << row("SHA-256", "<code class=\"hash\">" + xml_escape(id.mission_sha256) + "</code>") << input_rows(id)
    << row("command", "<code>" + xml_escape(id.command_line) + "</code>");
  std::string planner = xml_escape(r.algorithm);
  if (!s.preset.empty()) planner = "preset <b>" + xml_escape(s.preset) + "</b>: " + planner;
  h << row("planner", planner + ", options " + xml_escape(params_text(s.params)) +
                          (r.energy_ignored ? ", <b>energy ignored</b> (p_energy = 0)" : ""))
    << row("search", std::to_string(r.islands) + " island(s) &times; " + std::to_string(s.particles) +
                         " particles &times; " + std::to_string(s.iterations) + " iterations, " +
                         std::to_string((r.path.size() >= 2 ? r.path.size() - 2 : 0) +
                                        static_cast<std::size_t>(in.merged_waypoints)) +
                         " waypoints, seed " + std::to_string(r.seed) + ", deadline " + fixed(s.deadline_s, "%g s") +
                         "; stop: " + optim::to_string(r.stop) + ", " + std::to_string(r.evaluations) +
                         " evaluations in " + fixed(r.wall_time_s, "%.3f s"))
    << row("planned by", xml_escape(id.planned_by));
  if (!r.path.empty()) {
    const Vec3& start = r.path.front();
    const double ground = m.world.terrain.height_at(start.x(), start.y());
    std::string home;
    if (m.geo) {
      const auto g = m.geo->to_geodetic({start.x(), start.y(), ground});
      home = "lat " + fixed(g.lat_deg, "%.7f") + ", lon " + fixed(g.lon_deg, "%.7f") + ", ground " +
             fixed(g.alt_amsl_m, "%.2f m AMSL");
    } else {
      home = "x " + fixed(start.x(), "%.2f") + " m, y " + fixed(start.y(), "%.2f") +
             " m (ENU; no geodetic reference: set area.origin for vehicle files)";
    }
    h << row("home (take-off)", home + "; take-off to " + fixed(start.z() - ground, "%.2f m") + " above it");
  }
  h << row("vehicle", "cruise " + fixed(m.vehicle.cruise_speed_mps, "%.1f m/s") + ", safety radius " +
                          fixed(m.vehicle.safety_radius_m, "%.2f m") + ", corner radius (WPNAV_RADIUS) " +
                          fixed(m.vehicle.wp_radius_m, "%.2f m") +
                          (in.merged_waypoints > 0 ? ", " + std::to_string(in.merged_waypoints) +
                                                         " waypoint(s) inside the acceptance radius (" +
                                                         fixed(m.vehicle.acceptance_radius_m, "%.2f m") + ") merged"
                                                   : std::string()))
    << "</table>\n";
  return h.str();
}

// Every term of J (cost-model.md section 5), the energy term included.
std::string cost_table(const ReportInputs& in) {
  const auto& c = in.result.cost;
  const double p_energy = in.result.energy_ignored ? 0.0 : in.mission.weights.energy;
  std::ostringstream h;
  h << "<table>\n<tr><th>term</th><th>value</th><th>what it is</th></tr>\n"
    << "<tr><td>J_range</td><td class=\"num\">" << fixed(c.J_range, "%.4f")
    << "</td><td>path length (m), times p_range</td></tr>\n"
    << "<tr><td>J_safe</td><td class=\"num\">" << fixed(c.J_safe, "%.4f")
    << "</td><td>collision penalty: segments within r + r_safe of a tree"
    << (in.mission.world.prisms.empty() ? "" : " or r_safe of a building") << "</td></tr>\n"
    << "<tr><td>J_task</td><td class=\"num\">" << fixed(c.J_task, "%.4f")
    << "</td><td>altitude-band penalty at the monitoring points</td></tr>\n"
    << "<tr><td>J_area</td><td class=\"num\">" << fixed(c.J_area, "%.4f")
    << "</td><td>outside a polygon field (0 for a rectangle)</td></tr>\n"
    << "<tr><td>energy term</td><td class=\"num\">" << fixed(p_energy * c.J_energy, "%.4f") << "</td><td>p_energy "
    << fixed(p_energy, "%g") << " &times; J_energy " << fixed(c.J_energy, "%.6f") << " (E "
    << fixed(c.energy_J, "%.0f J") << " / E_max)</td></tr>\n"
    << "<tr class=\"total\"><td>J_total</td><td class=\"num\">" << fixed(c.J_total, "%.4f")
    << "</td><td>the sum: what the planner minimised</td></tr>\n</table>\n";
  return h.str();
}

}  // namespace

std::string checks_table_html(const mission::Mission& m, const cost::CostBreakdown& c,
                              const std::vector<CheckFinding>& findings) {
  std::map<std::string, std::string> worst;
  for (const auto& f : findings) worst[f.check] += (worst[f.check].empty() ? "" : "; ") + f.where;
  const auto check = [&](const char* name, bool ok, const std::string& meaning) {
    std::string w = worst.count(name) ? xml_escape(worst[name]) : ok ? "" : "(see the problems below)";
    return std::string("<tr><td>") + name + "</td><td class=\"" + (ok ? "ok\">&#10004; yes" : "bad\">&#10008; NO") +
           "</td><td>" + meaning + "</td><td>" + (w.empty() ? "&ndash;" : "<span class=\"bad\">" + w + "</span>") +
           "</td></tr>\n";
  };
  std::ostringstream h;
  h << "<table>\n<tr><th>check</th><th>passed</th><th>meaning</th><th>worst violation</th></tr>\n"
    << check("collision_free", c.collision_free,
             "no segment comes within the safety radius (" + fixed(m.vehicle.safety_radius_m, "%.2f m") +
                 ") of a tree" + (m.world.prisms.empty() ? "" : " or a building") + "; min clearance " +
                 clearance_margin_text(m, c.min_clearance_m))
    << check("feasible", c.feasible, "no collision cost, a finite altitude cost (the paper's meaning)")
    << check("above_terrain", c.above_terrain, "every 0.25 m sample is above the terrain")
    << check("within_band", c.within_band,
             "every 0.25 m sample is " + fixed(m.band.min_m, "%.2f") + " to " + fixed(m.band.max_m, "%.2f m") +
                 " above the terrain")
    << check("inside_area", c.inside_area, "every segment lies inside the field")
    << check("within_limits", c.within_limits,
             "the flight stays within vehicle.airspeed_max_mps (" + fixed(m.vehicle.airspeed_max_mps, "%.1f m/s") +
                 ") and comes to rest at the goal; airspeed at most " + fixed(c.max_airspeed_mps, "%.2f m/s"))
    << check("within_battery", c.within_battery,
             std::string(c.takeoff_landing_J > 0 ? "the flight's energy with its TAKEOFF and LAND"
                                                 : "the flight's energy") +
                 " leaves the reserve (" + fixed(100 * m.vehicle.energy.reserve, "%.0f %%") +
                 " of the battery) untouched; margin to it " +
                 fixed(io::sign_off_figures(m, c).battery_margin_to_reserve_J, "%.0f J"))
    << check("flyable", c.flyable, "all of the above: what a vehicle may be given") << "</table>\n";
  return h.str();
}

// One row per waypoint: where, the three altitudes, and the leg to it at
// its speed.
std::string waypoint_table_html(const mission::Mission& m, const Path& path, const std::vector<double>& speeds,
                                const std::string& stem, const std::vector<double>& holds_s) {
  const auto rows = waypoint_table(m, path, speeds, holds_s);
  std::ostringstream h;
  h << "<table class=\"wp\">\n<tr><th>#</th>"
    << (m.geo ? "<th>lat</th><th>lon</th><th>AMSL (m)</th>" : "<th>x (m)</th><th>y (m)</th><th>z (m)</th>")
    << "<th>AGL (m)</th><th>rel. home (m)</th><th>leg (m)</th><th>speed (m/s)</th><th>leg time (s)</th>"
       "<th>distance (m)</th><th>time (s)</th></tr>\n";
  for (const auto& r : rows) {
    const bool band_ok = r.agl_m >= m.band.min_m && r.agl_m <= m.band.max_m;
    h << "<tr><td>" << r.name << "</td>";
    if (r.geo)
      h << "<td>" << fixed(r.geo->lat_deg, "%.7f") << "</td><td>" << fixed(r.geo->lon_deg, "%.7f")
        << "</td><td class=\"num\">" << fixed(r.geo->alt_amsl_m, "%.2f") << "</td>";
    else
      h << "<td class=\"num\">" << fixed(r.enu.x(), "%.2f") << "</td><td class=\"num\">" << fixed(r.enu.y(), "%.2f")
        << "</td><td class=\"num\">" << fixed(r.enu.z(), "%.2f") << "</td>";
    h << "<td class=\"num" << (band_ok ? "" : " bad") << "\">" << fixed(r.agl_m, "%.2f") << "</td><td class=\"num\">"
      << fixed(r.above_home_m, "%.2f") << "</td>";
    if (r.leg_m > 0 || &r != &rows.front())
      h << "<td class=\"num\">" << fixed(r.leg_m, "%.2f") << "</td><td class=\"num\">" << fixed(r.leg_speed_mps, "%.1f")
        << "</td><td class=\"num\">" << fixed(r.leg_s, "%.1f") << "</td>";
    else
      h << "<td></td><td></td><td></td>";
    h << "<td class=\"num\">" << fixed(r.distance_m, "%.2f") << "</td><td class=\"num\">" << fixed(r.time_s, "%.1f")
      << "</td></tr>\n";
  }
  h << "</table>\n<p class=\"note\">AGL: above the terrain under the waypoint. rel. home: above the ground at the "
       "start, as "
    << xml_escape(stem) << ".waypoints and " << xml_escape(stem) << ".plan give it (frame 3). "
    << (m.vehicle.autopilot == mission::Autopilot::arducopter
            ? "leg and distance: along the straight lines between waypoints; ArduCopter rounds each corner it "
              "passes, and the flight checks sample the track it flies (its length: Result)."
            : "Between waypoints the vehicle flies the straight segment the flight checks sampled.")
    << "</p>\n";
  return h.str();
}

namespace {

// The speeds flown and, in wind, the wind; for a plan at one fixed speed
// what the best speed would save.
std::string speed_rows(const ReportInputs& in) {
  const auto& c = in.result.cost;
  const auto& m = in.mission;
  std::ostringstream h;
  if (!c.speeds_mps.empty()) {
    const auto [lo, hi] = std::minmax_element(c.speeds_mps.begin(), c.speeds_mps.end());
    std::string speeds = *lo == *hi ? fixed(*lo, "%.2f m/s") : fixed(*lo, "%.2f") + " to " + fixed(*hi, "%.2f m/s");
    speeds += m.vehicle.speed_range ? " (chosen by the planner in " + fixed(m.vehicle.speed_range->min_mps, "%g") +
                                          " to " + fixed(m.vehicle.speed_range->max_mps, "%g m/s)")
                                    : " (the cruise speed)";
    if (c.energy_model == mission::EnergyModelKind::momentum)
      speeds += "; airspeed at most " + fixed(c.max_airspeed_mps, "%.2f m/s") + " (limit " +
                fixed(m.vehicle.airspeed_max_mps, "%.1f") + ")";
    h << row("speeds", speeds);
  }
  h << row("wind", m.wind.speed_mps > 0 ? fixed(m.wind.speed_mps, "%.1f m/s") + " from " +
                                              fixed(m.wind.from_deg, "%.0f") + " deg (the arrow on the top view)"
                                        : std::string("calm assumed (no wind in the mission)"));
  if (in.speed_note) h << row("best speed", xml_escape(*in.speed_note));
  return h.str();
}

std::string plots_html(const ReportInputs& in) {
  static const std::map<std::string, std::string> captions{
      {"top-view", "The field from above: trees with their safety margins, the path and its numbered waypoints."},
      {"altitude",
       "Altitude along the path over the terrain under it, the altitude band, and the trees beside "
       "and under the path."},
      {"power",
       "Power drawn along the path (cost-model.md section 4 or 4c: with the momentum model the ramps at "
       "every corner show) and the battery used so far."}};
  std::map<std::string, std::string> failed;
  for (const auto& f : in.plot_failures) failed[f.plot] = f.reason;
  std::ostringstream h;
  for (const char* plot : kPathPlotNames) {
    const std::string svg = failed.count(plot) ? "" : inline_svg(in.plots_dir + "/" + plot + ".svg");
    h << "<figure>";
    if (svg.empty())
      h << "<p class=\"bad missing\">No " << plot
        << " plot: " << xml_escape(failed.count(plot) ? failed[plot] : "its SVG is missing or unreadable") << "</p>";
    else
      h << svg;
    h << "<figcaption>" << captions.at(plot) << "</figcaption></figure>\n";
  }
  return h.str();
}

// What opens `f`: a file of one plan by its name, a sortie's
// (mission-2.plan) as the plan's file of its kind.
std::string file_use(const std::string& f) {
  static const std::map<std::string, std::string> what{
      {"result.json", "every figure of this page, machine-readable"},
      {"mission.waypoints", "ArduPilot Mission Planner: Plan &rsaquo; Load WP File"},
      {"mission.UNSAFE-NOT-FLYABLE.waypoints", "written by --force-unsafe for a path that is NOT flyable"},
      {"mission.plan", "QGroundControl: Plan &rsaquo; Open (mission, geofence)"},
      {"mission.kml", "Google Earth: path, waypoints, trees and buildings (extruded), no-fly zones, field"},
      {"mission.param",
       "load on the vehicle BEFORE the mission: Mission Planner: Config &rsaquo; Full Parameter List "
       "&rsaquo; Load from file; QGroundControl: Parameters &rsaquo; Tools &rsaquo; Load from file"},
      {"comparison.json", "the plan, its energy-ignored twin and RRT* side by side"},
      {"report.html", "this page"}};
  if (what.count(f)) return what.at(f);
  const std::string prefix = "mission-";
  const auto dot = f.find('.');
  if (f.rfind(prefix, 0) == 0 && dot != std::string::npos && dot > prefix.size() &&
      f.find_first_not_of("0123456789", prefix.size()) == dot) {
    const auto kind = what.find("mission" + f.substr(dot));
    if (kind != what.end() && kind->first != "mission.param")
      return kind->second + " (sortie " + f.substr(prefix.size(), dot - prefix.size()) + ")";
  }
  return "";
}

}  // namespace

std::string files_table_html(const std::vector<std::string>& files) {
  std::ostringstream h;
  h << "<table>\n<tr><th>file</th><th>open it with</th></tr>\n";
  for (const auto& f : files) {
    std::string use = file_use(f);
    if (use.empty() && f.size() > 8 && f.compare(f.size() - 8, 8, ".geojson") == 0) use = "QGIS, ogr2ogr: one layer";
    if (use.empty() &&
        (f.size() > 4 && (f.compare(f.size() - 4, 4, ".png") == 0 || f.compare(f.size() - 4, 4, ".svg") == 0)))
      use = "a plot (also on this page)";
    h << "<tr><td><a href=\"" << xml_escape(f) << "\">" << xml_escape(f) << "</a></td><td>" << use << "</td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

const char* const kReportStyle =
    "body{font-family:'DejaVu Sans',Arial,sans-serif;margin:2em auto;max-width:1060px;color:#222;padding:0 1em;"
    "line-height:1.35}"
    "h1{font-size:1.6em;margin-bottom:0.1em}h2{font-size:1.2em;border-bottom:2px solid #e0e0e0;padding-bottom:3px;"
    "margin-top:1.6em}.sub{color:#666;margin-top:0}"
    "table{border-collapse:collapse;margin:0.6em 0;font-size:0.92em}td,th{border:1px solid #d0d0d0;padding:4px 9px;"
    "text-align:left;vertical-align:top}th{background:#f5f5f5}table.kv th{width:9.5em}"
    "td.num{text-align:right;font-variant-numeric:tabular-nums}tr.total td{font-weight:bold;background:#fafafa}"
    "table.wp td,table.wp th{padding:3px 7px}code{font-size:0.92em}code.hash{word-break:break-all}"
    ".ok{color:#2e7d32;font-weight:bold}.bad{color:#c62828;font-weight:bold}"
    ".verdict{font-size:1.25em;padding:0.6em 0.8em;border-radius:6px;margin:1em 0}"
    ".flyable{background:#e8f5e9;border:1px solid #a5d6a7}.unsafe{background:#ffebee;border:1px solid #ef9a9a}"
    ".note{color:#555;font-size:0.88em}figure{margin:1em 0}figcaption{color:#555;font-size:0.9em}"
    ".missing{border:1px dashed #c62828;padding:1em}"
    "svg{max-width:100%;height:auto;display:block}"
    ".signoff td{height:2.4em;min-width:14em}"
    "@media print{body{margin:0;max-width:none}h2{page-break-after:avoid}figure,table{page-break-inside:avoid}"
    "a{color:inherit;text-decoration:none}}";

std::string render_report_html(const ReportInputs& in) {
  const auto& m = in.mission;
  const auto& c = in.result.cost;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>uavplan report: "
    << xml_escape(m.name) << "</title>\n<style>\n"
    << kReportStyle << "\n</style></head><body>\n";
  h << "<h1>Flight plan: " << xml_escape(m.name) << "</h1>\n<p class=\"sub\">" << xml_escape(in.identity.version)
    << " &middot; " << xml_escape(in.identity.generated_utc) << " UTC</p>\n";
  h << "<p class=\"verdict ";
  if (c.flyable)
    h << "flyable\">&#10004; FLYABLE: every flight check passed";
  else if (in.vehicle_file)
    h << "unsafe\">&#10008; NOT FLYABLE: written only as " << xml_escape(*in.vehicle_file)
      << " (--force-unsafe); do not fly it";
  else
    h << "unsafe\">&#10008; NOT FLYABLE: no file a vehicle could fly was written";
  h << "</p>\n";
  if (!in.findings.empty()) {
    h << "<h2 class=\"bad\">Problems</h2>\n<ul>\n";
    for (const auto& f : in.findings) h << "<li><b>" << f.check << "</b>: " << xml_escape(f.where) << "</li>\n";
    h << "</ul>\n";
  }
  if (!in.warnings.empty() || !m.notes.empty()) {
    h << "<h2>Warnings</h2>\n<ul>\n";
    for (const auto& w : in.warnings) h << "<li>" << xml_escape(w) << "</li>\n";
    for (const auto& n : m.notes) h << "<li>note: " << xml_escape(n) << "</li>\n";
    h << "</ul>\n";
  }
  h << "<h2>What was planned</h2>\n" << identity_table(in);
  const auto signoff = io::sign_off_figures(m, c);
  h << "<h2>Result</h2>\n<table class=\"kv\">\n"
    << row("length", xml_escape(length_as_flown(in.result.path, c.length_m)))
    << row("flight time", fixed(signoff.total_time_s, "%.1f s") + " in all: " + xml_escape(signoff.time_includes) +
                              " (the path alone " + fixed(c.flight_time_s, "%.1f s") + ")")
    << row("height above ground", fixed(c.lowest_agl_m, "%.2f") + " to " + fixed(c.highest_agl_m, "%.2f m") +
                                      " along the path as flown (0.25 m samples; the band is " +
                                      fixed(m.band.min_m, "%.2f") + " to " + fixed(m.band.max_m, "%.2f m") + ")")
    << row("energy", fixed(c.energy_J, "%.0f J") + " (" + fixed(c.battery_percent, "%.2f") + " % of the battery, " +
                         mission::to_string(c.energy_model) + " model)")
    << row("battery at landing", fixed(signoff.battery_left_percent, "%.1f %%") +
                                     " left after take-off, the path and " + "landing (those two at hover power, " +
                                     fixed(signoff.takeoff_landing_J, "%.0f J") + "); the reserve is " +
                                     fixed(100 * in.mission.vehicle.energy.reserve, "%.0f %%") +
                                     (c.within_battery ? "" : ": <b class=\"bad\">under the reserve</b>"))
    << row("battery margin", fixed(signoff.battery_margin_to_reserve_J, "%.0f J") + " to the reserve") << speed_rows(in)
    << row("min clearance", clearance_margin_text(in.mission, c.min_clearance_m) +
                                (in.clearance ? "; closest " + xml_escape(*in.clearance) : std::string()))
    << "</table>\n";
  h << "<h2>Flight checks</h2>\n" << checks_table_html(m, c, in.findings);
  h << "<h2>Waypoints</h2>\n" << waypoint_table_html(m, in.result.path, in.result.speeds, "mission");
  if (in.comparison) h << comparison_html(m, *in.comparison);
  h << "<h2>Plots</h2>\n" << plots_html(in);
  h << "<h2>Files</h2>\n" << files_table_html(in.files);
  // What the planner minimised: for whoever tunes it, not what is flown.
  h << "<details><summary><b>Cost (J_total and every term)</b>: what the planner minimised</summary>\n"
    << cost_table(in) << "</details>\n";
  h << "<h2>Sign-off</h2>\n<p>Checked on the flight "
    << (c.autopilot == mission::Autopilot::arducopter ? "ArduCopter 4.x makes of the file" : "profile of the path")
    << ": collision_free, feasible, above_terrain, within_band, inside_area, within_limits and within_battery "
       "(above), with the vehicle parameters under What was planned; the wind assumed: "
    << xml_escape(io::sign_off_figures(m, c).wind)
    << ".</p>\n<table class=\"signoff\">\n<tr><th>checked by</th><td></td></tr>\n"
       "<tr><th>signature</th><td></td></tr>\n<tr><th>date</th><td></td></tr>\n</table>\n</body></html>\n";
  return h.str();
}

}  // namespace uavplan::cli
