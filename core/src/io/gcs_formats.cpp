#include "uavplan/io/gcs_formats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "uavplan/cost/energy_model.hpp"
#include "uavplan/io/mavlink_commands.hpp"
#include "uavplan/io/speed_commands.hpp"
#include "uavplan/mission/limits.hpp"

namespace uavplan::io {

namespace {

using mavlink::kDoChangeSpeed, mavlink::kNavLand, mavlink::kNavTakeoff, mavlink::kNavWaypoint;
constexpr int kFrameRelativeAlt = mavlink::kFrameGlobalRelativeAlt;

const geodesy::LocalFrame& frame_of(const mission::Mission& m) {
  if (!m.geo) throw std::invalid_argument("this format needs a mission with a geodetic reference");
  return *m.geo;
}

double home_amsl(const mission::Mission& m, const Path& path) {
  const Vec3& s = path.front();
  return m.geo->to_geodetic({s.x(), s.y(), m.world.terrain.height_at(s.x(), s.y())}).alt_amsl_m;
}

nlohmann::json simple_item(int id, int command, int frame, std::array<double, 7> params) {
  nlohmann::json p = nlohmann::json::array();
  for (double v : params) p.push_back(v);
  return {{"autoContinue", true}, {"command", command}, {"doJumpId", id},
          {"frame", frame},       {"params", p},        {"type", "SimpleItem"}};
}

/// The least horizontal distance from the path to `centre`: a tree the path
/// flies over (a shrub under the band) must get no fence, since ArduPilot's
/// exclusion circles have no top.
double horizontal_distance(const Path& path, const Vec2& centre) {
  double best = path.empty() ? INFINITY : (path.front().head<2>() - centre).norm();
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    const Vec2 a = path[j].head<2>(), b = path[j + 1].head<2>();
    const Vec2 d = b - a;
    const double t = d.squaredNorm() > 0 ? std::clamp((centre - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * d - centre).norm());
  }
  return best;
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 allows no control characters but tab and newlines.
        out += (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\n') ? ' ' : ch;
    }
  }
  return out;
}

std::string to_qgc_plan(const mission::Mission& m, const Path& path) {
  const auto flight = cost::EnergyModel(m.vehicle, m.wind).fly(path);
  return to_qgc_plan(m, path, flight.speeds_mps, flight.leg_time_s);
}

std::string to_qgc_plan(const mission::Mission& m, const Path& path, const std::vector<double>& speeds_mps,
                        const std::vector<double>& leg_time_s, const WaypointFileOptions& options) {
  const auto& geo = frame_of(m);
  if (path.size() < 2) throw std::invalid_argument("a path needs a start and a goal");
  const double home_alt = home_amsl(m, path);
  const auto home = geo.to_geodetic({path.front().x(), path.front().y(), 0});
  nlohmann::json items = nlohmann::json::array();
  int id = 1;
  items.push_back(
      simple_item(id++, kNavTakeoff, kFrameRelativeAlt,
                  {0, 0, 0, NAN, home.lat_deg, home.lon_deg, path.front().z() + geo.ref_alt_m() - home_alt}));
  // As in mission.waypoints: each segment's horizontal speed before the
  // waypoint it flies to, wherever it changes.
  const auto commands = speed_commands(path, speeds_mps);
  std::optional<double> first_speed;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (const auto& h = commands[i - 1]) {
      items.push_back(simple_item(id++, kDoChangeSpeed, kFrameRelativeAlt, {1, *h, -1, 0, 0, 0, 0}));
      if (!first_speed) first_speed = *h;
    }
    const auto g = geo.to_geodetic(path[i]);
    // Param 2, the acceptance radius, is the one the path was merged for:
    // PX4 takes it over NAV_ACC_RAD; ArduCopter ignores it.
    const double hold = i < options.holds_s.size() ? std::round(options.holds_s[i]) : 0.0;  // whole seconds
    items.push_back(
        simple_item(id++, kNavWaypoint, kFrameRelativeAlt,
                    {hold, m.vehicle.acceptance_radius_m, 0, NAN, g.lat_deg, g.lon_deg, g.alt_amsl_m - home_alt}));
  }
  const auto goal = geo.to_geodetic(path.back());
  items.push_back(simple_item(id, kNavLand, kFrameRelativeAlt, {0, 0, 0, NAN, goal.lat_deg, goal.lon_deg, 0}));
  // QGC writes NaN params as null.
  for (auto& item : items)
    for (auto& p : item["params"])
      if (p.is_number_float() && std::isnan(p.get<double>())) p = nullptr;

  nlohmann::json fence_polygon = nlohmann::json::array();
  for (const Vec2& v : m.world.area.outline()) {
    const auto g = geo.to_geodetic({v.x(), v.y(), 0});
    fence_polygon.push_back({g.lat_deg, g.lon_deg});
  }
  nlohmann::json circles = nlohmann::json::array();
  // Each tree the path passes beside fenced at its own radius, so that the
  // planned r_safe lies inside the fence as room for tracking error.
  for (const auto& c : m.world.obstacles) {
    if (horizontal_distance(path, c.center) <= c.radius) continue;
    const auto g = geo.to_geodetic({c.center.x(), c.center.y(), 0});
    circles.push_back(
        {{"circle", {{"center", {g.lat_deg, g.lon_deg}}, {"radius", c.radius}}}, {"inclusion", false}, {"version", 1}});
  }
  // Each building the path passes beside fenced at its footprint, as a tree
  // at its radius; one the path flies over gets none (fences have no top).
  // A no-fly zone is fenced at its polygon, the line no flight may cross:
  // its margin (margin_m) stays inside the fence as room for tracking error,
  // as r_safe does round a tree.
  nlohmann::json polygons = nlohmann::json::array();
  polygons.push_back({{"inclusion", true}, {"polygon", fence_polygon}, {"version", 1}});
  for (const auto& b : m.world.prisms) {
    bool over = false;
    for (std::size_t j = 0; j + 1 < path.size() && !over; ++j)
      over = world::footprint_distance(b.footprint, path[j].head<2>(), path[j + 1].head<2>()) == 0;
    if (over) continue;
    nlohmann::json corners = nlohmann::json::array();
    for (const Vec2& v : b.footprint) {
      const auto g = geo.to_geodetic({v.x(), v.y(), 0});
      corners.push_back({g.lat_deg, g.lon_deg});
    }
    polygons.push_back({{"inclusion", false}, {"polygon", std::move(corners)}, {"version", 1}});
  }
  // QGroundControl's own estimate flies cruiseSpeed until a change: the
  // first segment's. Each leg's time from the flight profile rides along
  // under a key of uavplan's own, which QGroundControl does not read.
  const double cruise = first_speed.value_or(m.vehicle.cruise_speed_mps);
  nlohmann::json legs = nlohmann::json::array();
  double total_time = 0;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    const double t = j < leg_time_s.size() ? leg_time_s[j] : 0.0;
    total_time += t;
    legs.push_back({{"to_waypoint", j + 1}, {"speed_mps", j < speeds_mps.size() ? speeds_mps[j] : 0.0}, {"time_s", t}});
  }
  const nlohmann::json plan = {
      {"fileType", "Plan"},
      {"groundStation", "uavplan"},
      {"version", 1},
      {"mission",
       {{"version", 2},
        {"firmwareType", 3},  // MAV_AUTOPILOT_ARDUPILOTMEGA
        {"vehicleType", 2},   // MAV_TYPE_QUADROTOR
        {"globalPlanAltitudeMode", 1},
        {"cruiseSpeed", cruise},
        {"hoverSpeed", cruise},
        {"plannedHomePosition", {home.lat_deg, home.lon_deg, home_alt}},
        {"items", items}}},
      {"geoFence", {{"version", 2}, {"polygons", polygons}, {"circles", circles}}},
      {"rallyPoints", {{"version", 2}, {"points", nlohmann::json::array()}}},
      {"uavplan",
       {{"energy_model", mission::to_string(m.vehicle.energy.model)}, {"flight_time_s", total_time}, {"legs", legs}}}};
  return plan.dump(2) + "\n";
}

}  // namespace uavplan::io
