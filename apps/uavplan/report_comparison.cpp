#include "report_comparison.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "uavplan/io/gcs_formats.hpp"

namespace uavplan::cli {

namespace {

std::string figure(double v, const char* fmt) {
  if (!std::isfinite(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, fmt, v);
  return text;
}

std::string yes(bool v) { return v ? "yes" : "<span class=\"bad\">no</span>"; }

}  // namespace

std::string comparison_html(const mission::Mission& m, const planning::Comparison& c) {
  std::vector<std::pair<std::string, const planning::PlanResult*>> sides{
      {c.planned.algorithm + " (the plan)", &c.planned}};
  if (c.energy_ignored) sides.emplace_back(c.planned.algorithm + ", energy-ignored", &*c.energy_ignored);
  const std::string margin = figure(c.margin_m, "%.1f m");
  for (const auto& b : c.baselines) {
    sides.emplace_back(planning::baseline_display_name(b.world.algorithm), &b.world);
    if (b.with_margin)
      sides.emplace_back(planning::baseline_display_name(b.world.algorithm) + ", trees +" + margin, &*b.with_margin);
  }
  std::ostringstream h;
  h << "<h2>Comparison</h2>\n<p>OMPL's planners with the plan's seed and a " << figure(c.budget_s, "%.3f")
    << " s wall-clock budget each, scored by the same cost model in the real world";
  if (c.margin_m > 0)
    h << "; &ldquo;trees +" << margin
      << "&rdquo;: planned in the trees widened by the planning margin the plan kept, like for like in clearance";
  h << ". Clearance: the closest pass beyond r + r_safe.</p>\n"
    << "<table>\n<tr><th>side</th><th>J_total</th><th>length flown (m)</th><th>energy (J)</th><th>flight (s)</th>"
       "<th>flyable</th><th>clearance (m)</th><th>planning (s)</th><th>first solution (s)</th></tr>\n";
  for (const auto& [name, r] : sides) {
    const bool found = r->path.size() >= 2;
    h << "<tr><td>" << io::xml_escape(name) << "</td>";
    if (!found) {
      h << "<td colspan=\"8\">no path in its budget</td></tr>\n";
      continue;
    }
    h << "<td class=\"num\">" << figure(r->cost.J_total, "%.4f") << "</td><td class=\"num\">"
      << figure(r->cost.length_m, "%.2f") << "</td><td class=\"num\">" << figure(r->cost.energy_J, "%.0f")
      << "</td><td class=\"num\">" << figure(r->cost.flight_time_s, "%.1f") << "</td><td>" << yes(r->cost.flyable)
      << "</td><td class=\"num\">" << figure(r->cost.min_clearance_m, "%.2f") << "</td><td class=\"num\">"
      << figure(r->wall_time_s, "%.3f") << "</td><td class=\"num\">"
      << (r->time_to_first_solution_s >= 0 ? figure(r->time_to_first_solution_s, "%.4f") : std::string("-"))
      << "</td></tr>\n";
  }
  h << "</table>\n";
  if (const auto note = planning::clearance_note(m, c)) h << "<p>" << io::xml_escape(*note) << "</p>\n";
  if (const auto none = planning::unfound_note(c)) h << "<p>" << io::xml_escape(*none) << ".</p>\n";
  return h.str();
}

}  // namespace uavplan::cli
