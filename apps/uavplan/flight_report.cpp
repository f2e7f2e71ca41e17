#include "flight_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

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
  if (!c.collision_free) {
    const world::ClearanceChecker checker(m.world, m.vehicle.safety_radius_m);
    const auto at = checker.closest_approach(path);
    const bool known =
        at && (at->prism ? at->obstacle < m.world.prisms.size() : at->obstacle < m.world.obstacles.size());
    if (known)
      out.push_back(
          {"collision_free", "segment " + std::to_string(at->segment) + " comes " + format("%.2f m", -at->clearance_m) +
                                 " inside the safety radius of " + (at->prism ? "building '" : "obstacle '") +
                                 (at->prism ? m.world.prisms[at->obstacle].id : m.world.obstacles[at->obstacle].id) +
                                 "' at " + mission::describe_position(m, at->where)});
    else
      out.push_back({"collision_free", "the path is not clear of the obstacles"});
  }
  if (c.J_safe > 0 && c.collision_free)
    out.push_back(
        {"feasible", "J_safe = " + format("%.3f", c.J_safe) + " (a segment crosses an obstacle's r + r_safe)"});
  for (const auto& v : cost::check_flight(m, path).violations)
    out.push_back({v.check, "segment " + std::to_string(v.segment) + " at " + mission::describe_position(m, v.where) +
                                " is " + v.detail});
  if (!c.within_limits || !c.within_battery) {
    const cost::EnergyModel energy(m.vehicle, m.wind);
    const bool momentum = energy.kind() == mission::EnergyModelKind::momentum;
    if (!c.within_limits && momentum) {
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

namespace {
// ArduCopter (4.x, S-curves) does not fly through an inner waypoint: it
// starts the turn within WPNAV_RADIUS of it (the mission's
// `vehicle.wp_radius_m`) and stays inside the triangle of the corner and
// the two points that far along its legs. Closest to the inside of the turn
// is the chord between those points: clear of every tree's r + r_safe, the
// cut corner is too (a tree small enough to fit inside the triangle aside).
// The largest radius whose chords are all clear, by bisection.
double chord_clearance(const world::ClearanceChecker& clearance, const Path& path, std::size_t i, double radius) {
  const Vec3 in = path[i - 1] - path[i], out = path[i + 1] - path[i];
  const double a = std::min(radius, 0.5 * in.norm()), b = std::min(radius, 0.5 * out.norm());
  if (!(a > 0) || !(b > 0)) return INFINITY;
  return clearance.min_clearance_m({path[i] + (a / in.norm()) * in, path[i] + (b / out.norm()) * out});
}

std::optional<std::string> corner_cut_warning(const mission::Mission& m, const Path& path) {
  const double radius = m.vehicle.wp_radius_m;
  if (path.size() < 3 || !(radius > 0)) return std::nullopt;
  const world::ClearanceChecker clearance(m.world, m.vehicle.safety_radius_m);
  double safe = radius, worst = INFINITY;
  std::size_t where = 0;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const double c = chord_clearance(clearance, path, i, radius);
    if (c >= 0) continue;
    if (c < worst) worst = c, where = i;
    double lo = 0, hi = std::min(safe, radius);
    for (int k = 0; k < 20; ++k)
      (chord_clearance(clearance, path, i, 0.5 * (lo + hi)) >= 0 ? lo : hi) = 0.5 * (lo + hi);
    safe = std::min(safe, lo);
  }
  if (!std::isfinite(worst)) return std::nullopt;
  return "corner at waypoint " + std::to_string(where) + ": cut as ArduCopter cuts it within WPNAV_RADIUS (" +
         format("%.2f m", radius) + ", vehicle.wp_radius_m) it passes " + format("%.2f m", -worst) + " inside " +
         std::string(m.world.prisms.empty() ? "a tree's r + r_safe" : "an obstacle's safety radius") +
         "; set WPNAV_RADIUS to at most " + format("%.0f cm", 100 * safe) + " (and vehicle.wp_radius_m to match)";
}
}  // namespace

std::vector<std::string> flight_warnings(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c) {
  auto out = flight_warnings(m, c);
  if (c.collision_free)
    if (auto w = corner_cut_warning(m, path)) out.push_back(*w);
  return out;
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
