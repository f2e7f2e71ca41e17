#include "flight_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/cost/energy_model.hpp"
#include "uavplan/cost/flight_checks.hpp"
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

std::vector<CheckFinding> check_findings(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c) {
  std::vector<CheckFinding> out;
  if (c.flyable) return out;
  // Where the checks failed: on the flight ArduCopter makes of the file
  // (its track's points carry the path's segment they fly), else the path.
  const cost::CostModel model(m);
  const std::optional<cost::FlownPath> flown = model.flown(path, c.speeds_mps);
  const Path& track = flown ? flown->track : path;
  auto segment_of = [&](std::size_t i) {
    return flown ? flown->track_segment[std::min(i, flown->track_segment.size() - 1)] : i;
  };
  if (!c.collision_free) {
    const world::ClearanceChecker checker(m.world, m.vehicle.safety_radius_m);
    const auto at = checker.closest_approach(track);
    const bool known =
        at && (at->prism ? at->obstacle < m.world.prisms.size() : at->obstacle < m.world.obstacles.size());
    if (known)
      out.push_back(
          {"collision_free", "segment " + std::to_string(segment_of(at->segment)) + " comes " +
                                 format("%.2f m", -at->clearance_m) + " inside the safety radius of " +
                                 (at->prism ? "building '" : "obstacle '") +
                                 (at->prism ? m.world.prisms[at->obstacle].id : m.world.obstacles[at->obstacle].id) +
                                 "' at " + mission::describe_position(m, at->where)});
    else
      out.push_back({"collision_free", "the path is not clear of the obstacles"});
  }
  if (c.J_safe > 0 && c.collision_free)
    out.push_back(
        {"feasible", "J_safe = " + format("%.3f", c.J_safe) + " (a segment crosses an obstacle's r + r_safe)"});
  for (const auto& v : cost::check_flight(m, track).violations)
    out.push_back({v.check, "segment " + std::to_string(segment_of(v.segment)) + " at " +
                                mission::describe_position(m, v.where) + " is " + v.detail});
  if (!c.within_limits || !c.within_battery) {
    const cost::EnergyModel energy(m.vehicle, m.wind);
    const bool momentum = energy.kind() == mission::EnergyModelKind::momentum;
    if (!c.within_limits && flown) {
      out.push_back({"within_limits",
                     flown->completed ? "the flight reaches " + format("%.2f m/s", c.max_airspeed_mps) +
                                            " airspeed, over vehicle.airspeed_max_mps (" +
                                            format("%.2f m/s", m.vehicle.airspeed_max_mps) + ")"
                                      : "the vehicle does not come to rest at the goal as ArduCopter flies the file"});
    } else if (!c.within_limits && momentum) {
      const auto flight = energy.fly(path, c.speeds_mps);
      out.push_back({"within_limits", "segment " + std::to_string(flight.max_airspeed_segment) + " flies at " +
                                          format("%.2f m/s", flight.max_airspeed_mps) +
                                          " airspeed, over vehicle.airspeed_max_mps (" +
                                          format("%.2f m/s", m.vehicle.airspeed_max_mps) + ")"});
    }
    if (!c.within_battery)
      out.push_back(
          {"within_battery", "the flight uses " + format("%.0f J", c.energy_J) + " (" +
                                 format("%.1f %%", c.battery_percent) + " of vehicle.energy.e_max_j), more than the " +
                                 format("%.0f %%", 100 * (1 - m.vehicle.energy.reserve)) + " the reserve of " +
                                 format("%.0f %%", 100 * m.vehicle.energy.reserve) + " leaves"});
  }
  if (out.empty()) out.push_back({"feasible", "J_task is not finite"});
  return out;
}

std::vector<std::string> flyability_problems(const mission::Mission& m, const Path& path,
                                             const cost::CostBreakdown& c) {
  std::vector<std::string> out;
  for (const auto& f : check_findings(m, path, c)) out.push_back(f.check + ": " + f.where);
  return out;
}

std::vector<std::string> flight_warnings(const mission::Mission& m, const Path&, const cost::CostBreakdown& c) {
  // ArduCopter's corner cuts are in the flight every check is taken on
  // (cost-model.md 4f): no separate advice on WPNAV_RADIUS.
  return flight_warnings(m, c);
}

std::vector<std::string> flight_warnings(const mission::Mission& m, const cost::CostBreakdown& c) {
  std::vector<std::string> out;
  if (c.min_clearance_m > 0 && c.min_clearance_m < m.vehicle.warn_clearance_m)
    out.push_back("clearance " + format("%.2f m", c.min_clearance_m) + " beyond the safety radius is under " +
                  "vehicle.warn_clearance_m (" + format("%.2f m", m.vehicle.warn_clearance_m) +
                  "): the planner keeps that margin where it makes the route at most " +
                  format("%.2g %%", 100 * planning::kMarginRouteBudget) + " longer, and found no wider way here");
  return out;
}

}  // namespace uavplan::cli
