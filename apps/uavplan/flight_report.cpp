#include "flight_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/cost/energy_model.hpp"
#include "uavplan/cost/flight_checks.hpp"
#include "uavplan/io/gis_layers.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/world/clearance.hpp"

namespace uavplan::cli {

namespace {

std::string format(const char* fmt, double v) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, v);
  return text;
}

}  // namespace

std::string LegNames::leg(std::size_t segment, std::size_t points) const {
  const std::size_t at = first + segment, named = file_points > 0 ? file_points : points;
  const std::string from = io::waypoint_name(at, named), to = io::waypoint_name(at + 1, named);
  std::string text = "the leg " + from + " -> " + to;
  if (at + 1 < items.size())
    text += " (items " + std::to_string(items[at]) + " -> " + std::to_string(items[at + 1]) + " of " + file + ")";
  else if (at + 1 < sources.size())
    text += " (" + sources[at] + " -> " + sources[at + 1] + ")";
  return text;
}

LegNames plan_leg_names(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c) {
  if (!m.geo || path.size() < 2) return {};
  LegNames names;
  names.items = io::mission_item_numbers(path, c.speeds_mps);
  return names;
}

namespace {

// The flight every check is taken on (ArduCopter's track, its points
// carrying the path's segment they fly), else the path.
struct Track {
  std::optional<cost::FlownPath> flown;
  const Path* path;
  [[nodiscard]] const Path& points() const { return flown ? flown->track : *path; }
  [[nodiscard]] std::size_t segment_of(std::size_t i) const {
    return flown ? flown->track_segment[std::min(i, flown->track_segment.size() - 1)] : i;
  }
};
Track track_of(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c,
               const std::vector<double>& holds_s = {}) {
  return {cost::CostModel(m).flown(path, c.speeds_mps, holds_s), &path};
}

std::optional<ClosestObstacle> closest_on(const mission::Mission& m, const Track& t) {
  const world::ClearanceChecker checker(m.world, m.vehicle.safety_radius_m);
  const auto at = checker.closest_approach(t.points());
  if (!at || (at->prism ? at->obstacle >= m.world.prisms.size() : at->obstacle >= m.world.obstacles.size()))
    return std::nullopt;
  ClosestObstacle o;
  o.building = at->prism;
  o.no_fly = at->prism && m.world.prisms[at->obstacle].no_fly;
  o.id = at->prism ? m.world.prisms[at->obstacle].id : m.world.obstacles[at->obstacle].id;
  o.radius_m = at->prism ? 0.0 : m.world.obstacles[at->obstacle].radius;
  o.margin_m = at->clearance_m;
  o.surface_m = at->clearance_m + m.vehicle.safety_radius_m;
  o.segment = t.segment_of(at->segment);
  return o;
}

}  // namespace

std::optional<ClosestObstacle> closest_obstacle(const mission::Mission& m, const Path& path,
                                                const cost::CostBreakdown& c, const std::vector<double>& holds_s) {
  return closest_on(m, track_of(m, path, c, holds_s));
}

std::string clearance_margin_text(const mission::Mission& m, double min_clearance_m) {
  if (m.world.obstacles.empty() && m.world.prisms.empty()) return "- (no obstacles)";
  char text[48] = "-";
  if (std::isfinite(min_clearance_m)) std::snprintf(text, sizeof text, "%.2f m", min_clearance_m);
  return std::string(text) + " beyond r + r_safe";
}

std::string clearance_text(const mission::Mission& m, const ClosestObstacle& o, const LegNames& names,
                           std::size_t points) {
  const std::string what = (o.no_fly ? "no-fly zone '" : o.building ? "building '" : "tree '") + o.id + "'";
  // A tree's radius is what the mission gives (a trunk or a crown), a building's a prism passed beside or above.
  const std::string surface = o.building ? "its walls or roof" : "its surface";
  const std::string r_safe = format("%.2f m", m.vehicle.safety_radius_m);
  std::string text = what + ": ";
  text += o.surface_m < 0 ? format("%.2f m", -o.surface_m) + " inside " + surface
                          : format("%.2f m", o.surface_m) + " from " + surface;
  text += ", " + format("%.2f m", std::abs(o.margin_m)) + (o.margin_m < 0 ? " inside" : " beyond") +
          (o.building ? " r_safe (" + r_safe + ")" : " r + r_safe = " + format("%.2f", o.radius_m) + " + " + r_safe);
  return text + ", on " + names.leg(o.segment, points);
}

std::vector<CheckFinding> check_findings(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c,
                                         const LegNames& names, const std::vector<double>& holds_s) {
  std::vector<CheckFinding> out;
  if (c.flyable) return out;
  const Track t = track_of(m, path, c, holds_s);
  const auto& flown = t.flown;
  const Path& track = t.points();
  const auto segment_of = [&](std::size_t i) { return t.segment_of(i); };
  if (!c.collision_free) {
    if (const auto o = closest_on(m, t))
      out.push_back({"collision_free", clearance_text(m, *o, names, path.size())});
    else
      out.push_back({"collision_free", "the path is not clear of the obstacles"});
  }
  if (c.J_safe > 0 && c.collision_free)
    out.push_back(
        {"feasible", "J_safe = " + format("%.3f", c.J_safe) + " (a segment crosses an obstacle's r + r_safe)"});
  for (const auto& v : cost::check_flight(m, track).violations)
    out.push_back({v.check, "on " + names.leg(segment_of(v.segment), path.size()) + ", at " +
                                mission::describe_position(m, v.where) + ", is " + v.detail});
  if (!c.within_limits || !c.within_battery) {
    const cost::EnergyModel energy(m.vehicle, m.wind);
    const bool momentum = energy.kind() == mission::EnergyModelKind::momentum;
    if (!c.within_limits && flown) {
      const std::string over = format("%.2f m/s", c.max_airspeed_mps) + " airspeed, over vehicle.airspeed_max_mps (" +
                               format("%.2f m/s", m.vehicle.airspeed_max_mps) + ")";
      if (flown->completed) {
        out.push_back({"within_limits", "the flight reaches " + over});
      } else {
        // Said first: a flight that never arrives (into a wind it cannot
        // fly against) makes every other figure the drift's (20 km "outside
        // the area" came first, and the wind went unnamed).
        std::string why = "the vehicle does not come to rest at the goal as ArduCopter flies the file";
        if (c.max_airspeed_mps > m.vehicle.airspeed_max_mps) why += " (it reaches " + over + ")";
        if (m.wind.speed_mps > 0)
          why += "; the wind, " + format("%.1f m/s", m.wind.speed_mps) + " from " +
                 format("%.0f deg", m.wind.from_deg) +
                 ", may be more than it can fly against (vehicle.tilt_max_deg, airspeed_max_mps): its other "
                 "figures are of where the wind takes it";
        out.insert(out.begin(), {"within_limits", why});
      }
    } else if (!c.within_limits && momentum) {
      const auto flight = energy.fly(path, c.speeds_mps);
      out.push_back({"within_limits", "on " + names.leg(flight.max_airspeed_segment, path.size()) + " it flies at " +
                                          format("%.2f m/s", flight.max_airspeed_mps) +
                                          " airspeed, over vehicle.airspeed_max_mps (" +
                                          format("%.2f m/s", m.vehicle.airspeed_max_mps) + ")"});
    }
    if (!c.within_battery) {
      const double used = c.energy_J + c.takeoff_landing_J;
      const std::string vertical =
          c.takeoff_landing_J > 0 ? " and its TAKEOFF and LAND " + format("%.0f J", c.takeoff_landing_J) : "";
      out.push_back({"within_battery", "the flight uses " + format("%.0f J", c.energy_J) + vertical + " (" +
                                           format("%.1f %%", 100 * used / m.vehicle.energy.e_max_j) +
                                           " of vehicle.energy.e_max_j), more than the " +
                                           format("%.0f %%", 100 * (1 - m.vehicle.energy.reserve)) +
                                           " the reserve of " + format("%.0f %%", 100 * m.vehicle.energy.reserve) +
                                           " leaves"});
    }
  }
  if (out.empty()) out.push_back({"feasible", "J_task is not finite"});
  return out;
}

std::vector<std::string> flyability_problems(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c,
                                             const LegNames& names) {
  std::vector<std::string> out;
  for (const auto& f : check_findings(m, path, c, names)) out.push_back(f.check + ": " + f.where);
  return out;
}

std::vector<std::string> flight_warnings(const mission::Mission& m, const Path&, const cost::CostBreakdown& c,
                                         bool margin_kept) {
  // ArduCopter's corner cuts are in the flight every check is taken on
  // (cost-model.md 4f): no separate advice on WPNAV_RADIUS.
  return flight_warnings(m, c, margin_kept);
}

std::vector<std::string> flight_warnings(const mission::Mission& m, const cost::CostBreakdown& c, bool margin_kept) {
  std::vector<std::string> out;
  if (c.min_clearance_m > 0 && c.min_clearance_m < m.vehicle.warn_clearance_m)
    out.push_back("clearance " + format("%.2f m", c.min_clearance_m) + " beyond r + r_safe is under " +
                  "vehicle.warn_clearance_m (" + format("%.2f m", m.vehicle.warn_clearance_m) + ")" +
                  (margin_kept ? ": the planner keeps that margin where it makes the route at most " +
                                     format("%.2g %%", 100 * planning::kMarginRouteBudget) +
                                     " longer, and found no wider way here"
                               : ""));
  return out;
}

bool planned_with_margin(const mission::Mission& m, const planning::PlanResult& r) {
  return !planning::is_sampling_planner(r.algorithm) && r.algorithm != "optimum" && !r.margin_dropped &&
         planning::planning_margin_m(m) > 0;
}

}  // namespace uavplan::cli
