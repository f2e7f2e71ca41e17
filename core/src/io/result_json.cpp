#include "uavplan/io/result_json.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "uavplan/cost/energy_model.hpp"
#include "uavplan/cost/held_flight.hpp"
#include "uavplan/cost/takeoff_landing.hpp"
#include "uavplan/io/autopilot_params.hpp"
#include "uavplan/io/number_text.hpp"

namespace uavplan::io {

namespace {
// JSON has no infinity: the spec writes +inf as null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json numbers(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(number(v));
  return out;
}
}  // namespace

nlohmann::json breakdown_to_json(const cost::CostBreakdown& b) {
  nlohmann::json j = {{"length_m", number(b.length_m)},
                      {"J_range", number(b.J_range)},
                      {"J_safe", number(b.J_safe)},
                      {"J_task", number(b.J_task)},
                      {"J_area", number(b.J_area)},
                      {"energy_J", number(b.energy_J)},
                      {"J_energy", number(b.J_energy)},
                      {"J_total", number(b.J_total)},
                      {"feasible", b.feasible},
                      {"collision_free", b.collision_free},
                      {"above_terrain", b.above_terrain},
                      {"within_band", b.within_band},
                      {"inside_area", b.inside_area},
                      {"within_limits", b.within_limits},
                      {"within_battery", b.within_battery},
                      {"flyable", b.flyable},
                      {"min_clearance_m", number(b.min_clearance_m)},
                      {"lowest_agl_m", number(b.lowest_agl_m)},
                      {"highest_agl_m", number(b.highest_agl_m)},
                      {"flight_time_s", number(b.flight_time_s)},
                      {"battery_percent", number(b.battery_percent)},
                      {"max_airspeed_mps", number(b.max_airspeed_mps)},
                      {"energy_model", mission::to_string(b.energy_model)},
                      {"speeds_mps", numbers(b.speeds_mps)},
                      {"leg_time_s", numbers(b.leg_time_s)}};
  if (b.autopilot == mission::Autopilot::arducopter) {  // cost-model.md 4f's fields
    j["autopilot"] = mission::to_string(b.autopilot);
    j["waypoint_times_s"] = numbers(b.waypoint_times_s);
    j["peak_speeds_mps"] = numbers(b.peak_speeds_mps);
    j["tilt_limited"] = b.tilt_limited;
  } else if (b.energy_model == mission::EnergyModelKind::momentum) {
    j["autopilot"] = mission::to_string(b.autopilot);
  }
  return j;
}

SignOffFigures sign_off_figures(const mission::Mission& m, const cost::CostBreakdown& b) {
  SignOffFigures f;
  const auto& e = m.vehicle.energy;
  const cost::TakeoffLanding vertical = cost::takeoff_landing(m, cost::EnergyModel(m.vehicle, m.wind));
  // What within_battery leaves: under arducopter it counts TAKEOFF and LAND (b.takeoff_landing_J).
  f.battery_margin_to_reserve_J = e.e_max_j * (1 - e.reserve) - b.energy_J - b.takeoff_landing_J;
  if (m.wind.speed_mps > 0)
    f.wind = number_text(m.wind.speed_mps) + " m/s from " + number_text(m.wind.from_deg) + " deg";
  else
    f.wind = "calm assumed (no wind in the mission)";
  const auto agl = [&](const Vec3& p) { return p.z() - m.world.terrain.height_at(p.x(), p.y()); };
  const bool arducopter = b.autopilot == mission::Autopilot::arducopter;
  const double landing_h = agl(m.goal);
  f.takeoff_s = vertical.takeoff_s;
  f.landing_s = vertical.landing_s;
  f.total_time_s = f.takeoff_s + b.flight_time_s + f.landing_s;
  // A newcomer read "98.3 % left" as the battery at landing: it was the path's energy alone.
  f.takeoff_landing_J = vertical.energy_j;
  f.battery_left_percent = 100 * (1 - (b.energy_J + f.takeoff_landing_J) / e.e_max_j);
  f.time_includes = "take-off to " + number_text(std::round(agl(m.start) * 100) / 100) + " m (climb_max_mps), " +
                    "the path as " + (arducopter ? "ArduCopter flies it" : "the profile flies it") + ", LAND from " +
                    number_text(std::round(landing_h * 100) / 100) +
                    " m (LAND_SPEED 0.5 m/s below 10 m); not arming, spool-up or disarming";
  return f;
}

nlohmann::json plan_result_to_json(const mission::Mission& mission, const planning::PlanResult& r,
                                   const std::vector<std::string>& warnings, const std::vector<std::string>& problems) {
  nlohmann::json j = breakdown_to_json(r.cost);
  const SignOffFigures s = sign_off_figures(mission, r.cost);
  j["warnings"] = warnings;
  j["problems"] = problems;
  j["notes"] = mission.notes;
  j["battery_margin_to_reserve_J"] = number(s.battery_margin_to_reserve_J);
  j["wind"] = s.wind;
  j["takeoff_time_s"] = number(s.takeoff_s);
  j["landing_time_s"] = number(s.landing_s);
  j["takeoff_landing_J"] = number(s.takeoff_landing_J);
  j["battery_left_percent"] = number(s.battery_left_percent);
  j["total_flight_time_s"] = number(s.total_time_s);
  j["total_flight_time_includes"] = s.time_includes;
  j["mission"] = mission.name;
  j["preset"] = mission.planner.preset.empty() ? nlohmann::json(nullptr) : nlohmann::json(mission.planner.preset);
  j["algorithm"] = r.algorithm;
  j["waypoints"] = r.path.size() >= 2 ? r.path.size() - 2 : 0;
  j["params"] = mission.planner.params;
  j["seed"] = r.seed;
  j["islands"] = r.islands;
  j["best_island"] = r.best_island;
  j["energy_ignored"] = r.energy_ignored;
  j["battery_margin_J"] = mission.vehicle.energy.e_max_j - r.cost.energy_J;
  if (r.cost.autopilot == mission::Autopilot::arducopter) {
    // The plan is right only for these: mission.param carries them to the vehicle.
    nlohmann::json params = nlohmann::json::object(), assumed = nlohmann::json::object();
    for (const auto& p : arducopter_parameters(mission.vehicle)) params[p.name] = p.value;
    for (const auto& p : assumed_arducopter_parameters()) assumed[p.name] = p.value;
    j["autopilot_parameters"] = params;
    j["autopilot_parameters_assumed"] = assumed;
  }
  j["stop_reason"] = r.islands_answered.empty() ? optim::to_string(r.stop) : "partial";
  if (!r.islands_answered.empty()) j["islands_answered"] = r.islands_answered;
  j["evaluations"] = r.evaluations;
  j["wall_time_s"] = r.wall_time_s;
  j["migration_wait_ms_per_epoch"] = r.migration_wait_ms_per_epoch;
  if (r.time_to_first_solution_s >= 0) j["time_to_first_solution_s"] = r.time_to_first_solution_s;
  j["iterations"] = r.convergence.size();
  nlohmann::json enu = nlohmann::json::array(), geo = nlohmann::json::array();
  for (const Vec3& p : r.path) {
    enu.push_back({p.x(), p.y(), p.z()});
    if (mission.geo) {
      const auto g = mission.geo->to_geodetic(p);
      geo.push_back({g.lat_deg, g.lon_deg, g.alt_amsl_m});
    }
  }
  j["waypoints_enu"] = enu;
  j["waypoints_geodetic"] = mission.geo ? geo : nlohmann::json(nullptr);
  // Where the frame is, and what each altitude is measured from.
  j["origin"] = mission.geo ? nlohmann::json{{"lat", mission.geo->origin_lat_deg()},
                                             {"lon", mission.geo->origin_lon_deg()},
                                             {"ref_alt_m", mission.geo->ref_alt_m()}}
                            : nlohmann::json(nullptr);
  j["altitude_reference"] = {
      {"waypoints_enu", "z: metres above the ENU origin (ref_alt_m AMSL); height above the terrain is z - T(x, y)"},
      {"waypoints_geodetic", "alt: metres AMSL"},
      {"mission.waypoints", "home row AMSL; the others relative to home (frame 3), from the planned altitudes"}};
  nlohmann::json curve = nlohmann::json::array();
  for (double c : r.convergence) curve.push_back(number(c));
  j["convergence"] = curve;
  return j;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  const std::filesystem::path temp = target.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot be written");
    out << text;
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);
      throw std::runtime_error(path + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw std::runtime_error(path + ": cannot be replaced: " + ec.message());
  }
}

}  // namespace uavplan::io
