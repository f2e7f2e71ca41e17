#include "report.hpp"

#include "uavplan/io/gcs_formats.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "uavplan/optim/termination.hpp"

namespace uavplan::cli {

namespace {

std::string fixed(double v, const char* fmt) {
  if (!std::isfinite(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, fmt, v);
  return text;
}

std::string check_row(const char* name, bool ok, const std::string& meaning) {
  return std::string("<tr><td>") + name + "</td><td class=\"" + (ok ? "ok\">&#10004; yes" : "bad\">&#10008; NO") +
         "</td><td>" + meaning + "</td></tr>\n";
}

// An SVG written by gnuplot, inlined (it is ours, but is escaped nowhere
// else: only its <svg> element on is kept, and no <script> can be in it).
std::string inline_svg(const std::string& file) {
  std::ifstream in(file);
  if (!in) return "<p class=\"bad\">(plot missing)</p>";
  std::stringstream text;
  text << in.rdbuf();
  std::string svg = text.str();
  const auto at = svg.find("<svg");
  if (at == std::string::npos || svg.find("<script") != std::string::npos)
    return "<p class=\"bad\">(plot unreadable)</p>";
  return svg.substr(at);
}

}  // namespace

std::string render_report_html(const ReportInputs& in) {
  const auto& m = in.mission;
  const auto& r = in.result;
  const auto& c = r.cost;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>uavplan report: "
    << io::xml_escape(m.name) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:2em;max-width:1100px;color:#222}h1{font-size:1.5em}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 10px;text-align:left}"
       ".ok{color:#2e7d32;font-weight:bold}.bad{color:#c62828;font-weight:bold}"
       ".verdict{font-size:1.3em;padding:0.6em;border-radius:6px}.flyable{background:#e8f5e9}.unsafe{background:#"
       "ffebee}"
       "svg{max-width:100%;height:auto;border:1px solid #eee;margin:0.5em 0}\n</style></head><body>\n";
  h << "<h1>Mission " << io::xml_escape(m.name) << "</h1>\n";
  h << "<p class=\"verdict "
    << (c.flyable ? "flyable\">&#10004; FLYABLE: every flight check passed"
                  : "unsafe\">&#10008; NOT FLYABLE: no vehicle file was written")
    << "</p>\n";
  h << "<h2>Summary</h2>\n<table>\n"
    << "<tr><th>planner</th><td>" << io::xml_escape(r.algorithm) << ", " << r.islands << " island(s), seed " << r.seed
    << (r.energy_ignored ? ", energy ignored" : "") << ", stop: " << optim::to_string(r.stop) << "</td></tr>\n"
    << "<tr><th>J_total</th><td>" << fixed(c.J_total, "%.4f") << " (range " << fixed(c.J_range, "%.3f") << ", safe "
    << fixed(c.J_safe, "%.3f") << ", task " << fixed(c.J_task, "%.3f") << ", area " << fixed(c.J_area, "%.3f")
    << ")</td></tr>\n"
    << "<tr><th>length</th><td>" << fixed(c.length_m, "%.2f m") << "</td></tr>\n"
    << "<tr><th>flight time</th><td>" << fixed(c.flight_time_s, "%.1f s") << " at "
    << fixed(m.vehicle.cruise_speed_mps, "%.1f m/s") << "</td></tr>\n"
    << "<tr><th>energy</th><td>" << fixed(c.energy_J, "%.0f J") << " (" << fixed(c.battery_percent, "%.2f")
    << " % of the battery)</td></tr>\n"
    << "<tr><th>min clearance</th><td>" << fixed(c.min_clearance_m, "%.2f m") << " beyond the safety radius of "
    << fixed(m.vehicle.safety_radius_m, "%.2f m") << "</td></tr>\n"
    << "<tr><th>waypoints</th><td>" << r.path.size() << " (start and goal included)</td></tr>\n</table>\n";
  h << "<h2>Flight checks</h2>\n<table>\n<tr><th>check</th><th>passed</th><th>meaning</th></tr>\n"
    << check_row("feasible", c.feasible, "no collision cost, finite altitude cost (the paper's meaning)")
    << check_row("collision_free", c.collision_free, "no segment's safety capsule touches a tree")
    << check_row("above_terrain", c.above_terrain, "every 0.25 m sample is above the terrain")
    << check_row(
           "within_band", c.within_band,
           "every sample is within the band " + fixed(m.band.min_m, "%.2f") + " to " + fixed(m.band.max_m, "%.2f m"))
    << check_row("inside_area", c.inside_area, "every segment lies inside the field")
    << check_row("flyable", c.flyable, "all of the above: what a vehicle may be given") << "</table>\n";
  if (!in.problems.empty()) {
    h << "<h2 class=\"bad\">Problems</h2>\n<ul>\n";
    for (const auto& p : in.problems) h << "<li>" << io::xml_escape(p) << "</li>\n";
    h << "</ul>\n";
  }
  if (!in.warnings.empty()) {
    h << "<h2>Warnings</h2>\n<ul>\n";
    for (const auto& w : in.warnings) h << "<li>" << io::xml_escape(w) << "</li>\n";
    h << "</ul>\n";
  }
  h << "<h2>Plots</h2>\n";
  for (const char* plot : {"top-view", "altitude", "power"})
    h << "<figure>" << inline_svg(in.plots_dir + "/" + plot + ".svg") << "</figure>\n";
  h << "<h2>Files</h2>\n<ul>\n";
  for (const auto& f : in.files)
    h << "<li><a href=\"" << io::xml_escape(f) << "\">" << io::xml_escape(f) << "</a></li>\n";
  h << "</ul>\n<p>Signed off by: ____________________ &nbsp; date: ____________</p>\n</body></html>\n";
  return h.str();
}

}  // namespace uavplan::cli
