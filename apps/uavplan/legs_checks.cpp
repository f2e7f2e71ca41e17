#include "legs_checks.hpp"

#include <cstdio>

#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/printable.hpp"

namespace uavplan::cli {

std::string sortie_file(std::size_t k, std::size_t sorties, const char* ext) {
  return sorties == 1 ? std::string("mission.") + ext : "mission-" + std::to_string(k + 1) + "." + ext;
}

LegNames sortie_names(const mission::Mission& m, const Path& path, const std::vector<double>& speeds,
                      const std::string& file) {
  LegNames names;
  names.file = file;
  names.file_points = path.size();
  if (m.geo && path.size() >= 2) names.items = io::mission_item_numbers(path, speeds);  // as to_qgc_wpl writes it
  return names;
}

mission::Mission sortie_mission(const mission::Mission& m, const planning::Sortie& sortie) {
  return planning::leg_mission(m, sortie.path.front(), sortie.path.back());
}

std::vector<CheckFinding> sortie_findings(const mission::Mission& m, const planning::Sortie& sortie,
                                          const LegNames& names) {
  return check_findings(sortie_mission(m, sortie), sortie.path, sortie.flight, names, sortie.holds_s);
}

std::string MissionProblem::text() const { return subject + ": " + check + ": " + where; }

namespace {

std::string leg_label(const mission::Mission& m, const planning::MissionPlan& plan, std::size_t i) {
  return "leg " + std::to_string(i + 1) + " (" + io::printable(planning::node_name(m, plan.legs[i].from)) + " -> " +
         io::printable(planning::node_name(m, plan.legs[i].to)) + ")";
}

// Where leg `position` of the sortie starts in the sortie's path.
std::size_t first_point(const planning::MissionPlan& plan, const planning::Sortie& sortie, std::size_t position) {
  std::size_t first = 0;
  for (std::size_t k = 0; k < position; ++k) first += plan.legs[sortie.legs[k]].result.path.size() - 1;
  return first;
}

}  // namespace

LegFindings leg_findings(const mission::Mission& m, const planning::MissionPlan& plan, std::size_t sortie,
                         std::size_t position) {
  const auto nodes = planning::tour_nodes(m);
  const auto& s = plan.sorties[sortie];
  const auto& leg = plan.legs[s.legs[position]];
  const mission::Mission lm = planning::leg_mission(m, nodes[leg.from], nodes[leg.to]);
  LegNames names = sortie_names(m, s.path, s.speeds, sortie_file(sortie, plan.sorties.size(), "waypoints"));
  names.first = first_point(plan, s, position);
  const Path& path = leg.result.path;
  const cost::CostBreakdown& c = leg.result.cost;
  return {check_findings(lm, path, c, names), flight_warnings(lm, path, c, planned_with_margin(lm, leg.result))};
}

std::vector<MissionProblem> mission_problems(const mission::Mission& m, const planning::MissionPlan& plan) {
  std::vector<MissionProblem> out;
  char line[200];
  for (std::size_t s = 0; s < plan.sorties.size(); ++s) {
    const auto& sortie = plan.sorties[s];
    const std::string subject = "sortie " + std::to_string(s + 1);
    for (std::size_t k = 0; k < sortie.legs.size(); ++k) {
      const std::size_t i = sortie.legs[k];
      if (plan.legs[i].result.cost.flyable) continue;
      const std::string label = leg_label(m, plan, i);
      const auto found = leg_findings(m, plan, s, k).problems;
      if (found.empty()) out.push_back({label, "flyable", "not flyable", s + 1, i + 1});
      for (const auto& f : found) out.push_back({label, f.check, f.where, s + 1, i + 1});
    }
    bool legs_flyable = true;
    for (const std::size_t i : sortie.legs) legs_flyable = legs_flyable && plan.legs[i].result.cost.flyable;
    if (!sortie.flight.flyable && legs_flyable) {
      // Legs that fly alone but not joined (holds, stops): where the file's
      // flight fails worst. The battery has its own line below.
      const auto names = sortie_names(m, sortie.path, sortie.speeds, sortie_file(s, plan.sorties.size(), "waypoints"));
      std::size_t said = 0;
      for (const auto& f : sortie_findings(m, sortie, names))
        if (f.check != "within_battery") out.push_back({subject, f.check, f.where + " (as flown)", s + 1, {}}), ++said;
      if (said == 0 && sortie.flight.within_battery)
        out.push_back({subject, "flyable", "not flyable as flown", s + 1, {}});
    }
    if (!sortie.flight.within_battery) {
      const auto& battery = m.vehicle.energy;
      std::snprintf(line, sizeof line, "needs %.0f J%s, over the %.0f J the battery leaves above its %.0f %% reserve%s",
                    sortie.flight.energy_J + sortie.flight.takeoff_landing_J,
                    sortie.flight.takeoff_landing_J > 0 ? " with its TAKEOFF and LAND" : "",
                    (1 - battery.reserve) * battery.e_max_j, 100 * battery.reserve,
                    m.sorties == mission::Sorties::automatic ? "" : " (sorties: auto splits it)");
      out.push_back({subject, "within_battery", line, s + 1, {}});
    }
    for (const double miss : sortie.visit_miss_m)
      if (miss > 0.5) {
        std::snprintf(line, sizeof line, "passes a visit point %.2f m off", miss);
        out.push_back({subject, "visit_reached", line, s + 1, {}});
      }
  }
  return out;
}

std::vector<std::string> mission_warnings(const mission::Mission& m, const planning::MissionPlan& plan) {
  std::vector<std::string> out;
  for (std::size_t s = 0; s < plan.sorties.size(); ++s)
    for (std::size_t k = 0; k < plan.sorties[s].legs.size(); ++k)
      for (const auto& w : leg_findings(m, plan, s, k).warnings)
        out.push_back(leg_label(m, plan, plan.sorties[s].legs[k]) + ": " + w);
  return out;
}

}  // namespace uavplan::cli
