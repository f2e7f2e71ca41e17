// report.html for a mission of several legs (issue 30): the verdict, the
// order chosen and why, a table of the sorties (what each flight's file
// costs the battery) and of the legs, the plots with every sortie, the
// files and the sign-off block. The page a person reads before the flights.
#include "legs_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "legs_checks.hpp"
#include "report.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/io/result_json.hpp"

namespace uavplan::cli {

namespace {

using io::xml_escape;

std::string fixed(double v, const char* fmt) { return report_fixed(v, fmt); }
std::string row(const std::string& name, const std::string& value) { return report_row(name, value); }

std::string verdict(bool good) { return good ? "<span class=\"ok\">yes</span>" : "<span class=\"bad\">NO</span>"; }

std::string node(const LegsReportInputs& in, std::size_t i) {
  return xml_escape(io::printable(planning::node_name(in.mission, i)));
}

std::string identity(const LegsReportInputs& in) {
  const auto& m = in.mission;
  const auto& id = in.identity;
  std::ostringstream h;
  h << "<table class=\"kv\">\n"
    << row("program", xml_escape(id.version)) << row("generated", xml_escape(id.generated_utc) + " (UTC)")
    << row("mission file", "<code>" + xml_escape(io::printable(id.mission_file)) + "</code>")
    << row("SHA-256", "<code class=\"hash\">" + xml_escape(id.mission_sha256) + "</code>") << input_rows(id)
    << row("command", "<code>" + xml_escape(id.command_line) + "</code>")
    << row("planner", xml_escape(m.planner.algorithm.empty() ? "the pool's default" : m.planner.algorithm) +
                          (m.planner.preset.empty() ? "" : " (preset " + xml_escape(m.planner.preset) + ")") +
                          ", seed " + std::to_string(m.planner.seed) + ", each leg planned as a mission of its own" +
                          (in.energy_ignored ? ", <b>energy ignored</b>" : ""))
    << row("planned by", xml_escape(id.planned_by))
    << row("vehicle", "cruise " + fixed(m.vehicle.cruise_speed_mps, "%.1f m/s") + ", safety radius " +
                          fixed(m.vehicle.safety_radius_m, "%.2f m") + ", battery " +
                          fixed(m.vehicle.energy.e_max_j, "%.0f J") + " with a reserve of " +
                          fixed(100 * m.vehicle.energy.reserve, "%.0f %%"))
    << "</table>\n";
  return h.str();
}

std::string order_html(const LegsReportInputs& in) {
  const auto& m = in.mission;
  const auto& o = in.plan.order;
  std::string tour = "start";
  for (const std::size_t v : o.visits) tour += " &rarr; " + node(in, v);
  tour += m.round_trip ? " &rarr; start" : " &rarr; goal";
  std::ostringstream h;
  h << "<table class=\"kv\">\n" << row("order", tour);
  if (m.visits.order == mission::VisitOrder::best)
    h << row("chosen",
             std::string(o.exact ? "the exact best order" : "a heuristic order") +
                 " of least total J on the legs' estimates (the reference routes), refined by the legs " +
                 "as planned; estimated J " + fixed(o.cost, "%.3f") +
                 (o.exact || o.lower_bound <= 0 ? std::string()
                                                : ", at most " + fixed(100 * (o.cost / o.lower_bound - 1), "%.1f %%") +
                                                      " above the best order's"));
  else
    h << row("chosen", "the order given (visit.order: given)");
  h << row("hold", fixed(m.visits.hold_s, "%.1f s") + " at each point") << "</table>\n";
  return h.str();
}

std::string sorties_html(const LegsReportInputs& in) {
  const auto& m = in.mission;
  std::ostringstream h;
  h << "<table>\n<tr><th>sortie</th><th>file</th><th>legs</th><th>length flown</th><th>time (with take-off, "
       "landing)</th><th>energy</th><th>battery left at landing</th><th>min clearance</th><th>points "
       "reached</th><th>flyable as flown</th></tr>\n";
  for (std::size_t s = 0; s < in.plan.sorties.size(); ++s) {
    const auto& sortie = in.plan.sorties[s];
    const auto& f = sortie.flight;
    const auto signoff = io::sign_off_figures(m, f);
    double worst_miss = 0;
    for (const double miss : sortie.visit_miss_m) worst_miss = std::max(worst_miss, miss);
    h << "<tr><td class=\"num\">" << s + 1 << "</td><td>"
      << (s < in.vehicle_files.size() ? xml_escape(in.vehicle_files[s]) : "none written") << "</td><td class=\"num\">"
      << sortie.legs.size() << "</td><td class=\"num\">" << fixed(f.length_m, "%.2f m") << "</td><td class=\"num\">"
      << fixed(signoff.total_time_s, "%.1f s") << "</td><td class=\"num\">" << fixed(f.energy_J, "%.0f J") << " ("
      << fixed(f.battery_percent, "%.1f %%") << ")</td><td class=\"num\">"
      << fixed(signoff.battery_left_percent, "%.1f %%")
      << (f.within_battery ? "" : " <b class=\"bad\">under the reserve</b>") << "</td><td class=\"num\">"
      << fixed(f.min_clearance_m, "%.2f m") << "</td><td>" << sortie.visit_miss_m.size() << " within "
      << fixed(worst_miss, "%.2f m") << "</td><td>" << verdict(f.flyable && f.within_battery) << "</td></tr>\n";
  }
  h << "</table>\n<p class=\"note\">Each sortie's file is flown as the autopilot flies it: at rest and holding "
       "at each point, landing at its end. Battery left counts take-off and landing at hover power.</p>\n";
  return h.str();
}

std::string legs_html(const LegsReportInputs& in) {
  std::ostringstream h;
  h << "<table>\n<tr><th>leg</th><th>sortie</th><th>from</th><th>to</th><th>length flown</th><th>time</th>"
       "<th>energy</th><th>J</th><th>min clearance</th><th>flyable</th></tr>\n";
  std::size_t number = 0;
  for (std::size_t s = 0; s < in.plan.sorties.size(); ++s)
    for (const std::size_t i : in.plan.sorties[s].legs) {
      const auto& leg = in.plan.legs[i];
      const auto& c = leg.result.cost;
      h << "<tr><td class=\"num\">" << ++number << "</td><td class=\"num\">" << s + 1 << "</td><td>"
        << node(in, leg.from) << "</td><td>" << node(in, leg.to) << "</td><td class=\"num\">"
        << fixed(c.length_m, "%.2f m") << "</td><td class=\"num\">" << fixed(c.flight_time_s, "%.1f s")
        << "</td><td class=\"num\">" << fixed(c.energy_J, "%.0f J") << "</td><td class=\"num\">"
        << fixed(c.J_total, "%.3f") << "</td><td class=\"num\">" << fixed(c.min_clearance_m, "%.2f m") << "</td><td>"
        << verdict(c.flyable) << "</td></tr>\n";
    }
  double length = 0, time = 0, energy = 0;  // the rows above, summed
  for (const auto& leg : in.plan.legs) {
    length += leg.result.cost.length_m, time += leg.result.cost.flight_time_s, energy += leg.result.cost.energy_J;
  }
  h << "<tr class=\"total\"><td colspan=\"4\">all legs, as planned</td><td class=\"num\">" << fixed(length, "%.2f m")
    << "</td><td class=\"num\">" << fixed(time, "%.1f s") << "</td><td class=\"num\">" << fixed(energy, "%.0f J")
    << "</td><td class=\"num\">" << fixed(in.plan.J_total, "%.3f") << "</td><td></td><td></td></tr>\n"
    << "<tr class=\"total\"><td colspan=\"4\">the sorties, as their files fly</td><td class=\"num\">"
    << fixed(in.plan.length_m, "%.2f m") << "</td><td class=\"num\">" << fixed(in.plan.flight_time_s, "%.1f s")
    << "</td><td class=\"num\">" << fixed(in.plan.energy_J, "%.0f J") << "</td><td class=\"num\">"
    << fixed(in.plan.J_flown, "%.3f") << "</td><td></td><td>" << verdict(in.plan.flyable) << "</td></tr>\n</table>\n"
    << "<p class=\"note\">A leg's time and energy are its own flight, start to end at rest; a sortie's file "
       "flies its legs joined, at rest and holding at each visit point: its figures (the sorties' table above) are "
       "that flight's.</p>\n";
  return h.str();
}

// Each sortie's file as the single-leg report shows a plan's: its flight
// checks, as flown with the holds, and its waypoints with the altitude
// relative to home that the GCS shows.
std::string sortie_sections(const LegsReportInputs& in) {
  std::ostringstream h;
  const std::size_t count = in.plan.sorties.size();
  for (std::size_t s = 0; s < count; ++s) {
    const auto& sortie = in.plan.sorties[s];
    const std::string file = sortie_file(s, count, "waypoints");
    const std::string stem = file.substr(0, file.rfind('.'));
    const mission::Mission flight = sortie_mission(in.mission, sortie);
    const auto findings =
        sortie_findings(in.mission, sortie, sortie_names(in.mission, sortie.path, sortie.speeds, file));
    h << "<h2>Sortie " << s + 1 << ": " << xml_escape(file) << (s < in.vehicle_files.size() ? "" : " (not written)")
      << "</h2>\n<h3>Flight checks</h3>\n"
      << checks_table_html(flight, sortie.flight, findings) << "<h3>Waypoints</h3>\n"
      << waypoint_table_html(flight, sortie.path, sortie.speeds, stem, sortie.holds_s);
  }
  return h.str();
}

std::string plots_html(const LegsReportInputs& in) {
  static const std::pair<const char*, const char*> plots[] = {
      {"top-view",
       "The field from above: trees with their safety margins, buildings and no-fly zones, each "
       "sortie's path."},
      {"altitude", "Altitude along the sorties, one after another, over the terrain under them, with the band."},
      {"power",
       "Power drawn in each sortie's flight as ArduCopter flies its file, holds and stops included, and the "
       "battery used."}};
  std::ostringstream h;
  for (const auto& [plot, caption] : plots) {
    std::string why;
    for (const auto& f : in.plot_failures)
      if (f.plot == plot) why = f.reason;
    const std::string svg = why.empty() ? inline_svg(in.plots_dir + "/" + plot + ".svg") : "";
    h << "<figure>";
    if (svg.empty())
      h << "<p class=\"bad missing\">No " << plot
        << " plot: " << xml_escape(why.empty() ? "its SVG is missing or unreadable" : why) << "</p>";
    else
      h << svg;
    h << "<figcaption>" << caption << "</figcaption></figure>\n";
  }
  return h.str();
}

}  // namespace

std::string render_legs_report_html(const LegsReportInputs& in) {
  const auto& m = in.mission;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>uavplan report: "
    << xml_escape(m.name) << "</title>\n<style>\n"
    << kReportStyle << "\n</style></head><body>\n";
  h << "<h1>Flight plan: " << xml_escape(m.name) << "</h1>\n<p class=\"sub\">" << m.visits.points.size()
    << " points in " << in.plan.sorties.size() << " sortie(s) &middot; " << xml_escape(in.identity.version)
    << " &middot; " << xml_escape(in.identity.generated_utc) << " UTC</p>\n";
  if (in.plan.flyable && !in.vehicle_files.empty())
    h << "<p class=\"verdict flyable\">&#10004; FLYABLE: every sortie passed every check as flown</p>\n";
  else if (!in.plan.flyable && !in.vehicle_files.empty())
    h << "<p class=\"verdict unsafe\">&#10008; NOT FLYABLE: the vehicle files --force-unsafe wrote must not be "
         "flown</p>\n";
  else
    h << "<p class=\"verdict unsafe\">&#10008; " << (in.plan.flyable ? "NO VEHICLE FILE" : "NOT FLYABLE")
      << ": no file a vehicle could fly was written</p>\n";
  if (!in.problems.empty()) {
    h << "<h2 class=\"bad\">Problems</h2>\n<ul>\n";
    for (const auto& p : in.problems) h << "<li>" << xml_escape(p) << "</li>\n";
    h << "</ul>\n";
  }
  h << "<h2>What was planned</h2>\n" << identity(in);
  h << "<h2>Order</h2>\n" << order_html(in);
  h << "<h2>Sorties</h2>\n" << sorties_html(in);
  h << "<h2>Legs</h2>\n" << legs_html(in);
  h << sortie_sections(in);
  h << "<h2>Plots</h2>\n" << plots_html(in);
  h << "<h2>Files</h2>\n" << files_table_html(in.files);
  h << "<h2>Sign-off</h2>\n<p>Checked on the flight "
    << (m.vehicle.autopilot == mission::Autopilot::arducopter
            ? "ArduCopter 4.x makes of each sortie's file (mission.param: the parameters the vehicle must have)"
            : "profile of each sortie's path (autopilot: trapezoid)")
    << ", every point reached within 0.5 m, nothing inside a "
       "tree's r + r_safe or a no-fly zone's margin, each sortie within the battery above its reserve.</p>\n"
       "<table class=\"signoff\">\n<tr><th>checked by</th><td></td></tr>\n"
       "<tr><th>signature</th><td></td></tr>\n<tr><th>date</th><td></td></tr>\n</table>\n</body></html>\n";
  return h.str();
}

}  // namespace uavplan::cli
