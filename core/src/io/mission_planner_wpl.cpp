#include "uavplan/io/mission_planner_wpl.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "uavplan/cost/energy_model.hpp"
#include "uavplan/io/mavlink_commands.hpp"
#include "uavplan/io/speed_commands.hpp"

namespace uavplan::io {

namespace {

using mavlink::kDoChangeSpeed, mavlink::kFrameGlobal, mavlink::kNavLand, mavlink::kNavTakeoff, mavlink::kNavWaypoint;
constexpr int kFrameRelativeAlt = mavlink::kFrameGlobalRelativeAlt;

// 1e-9 degrees is 0.1 mm: the file holds the planned positions to better
// than a millimetre.
void row(std::string& out, int index, int current, int frame, int command, double lat, double lon, double alt,
         double p1 = 0, double p2 = 0, double p3 = 0) {
  char line[320];
  std::snprintf(line, sizeof line, "%d\t%d\t%d\t%d\t%g\t%g\t%g\t0\t%.9f\t%.9f\t%.4f\t1\n", index, current, frame,
                command, p1, p2, p3, lat, lon, alt);
  out += line;
}

}  // namespace

std::vector<int> mission_item_numbers(const Path& path, const std::vector<double>& speeds_mps) {
  std::vector<int> items;
  if (path.empty()) return items;
  int index = 1;  // 0 is home; the take-off flies to the start
  items.push_back(index++);
  const auto commands = speed_commands(path, speeds_mps);  // as to_qgc_wpl interleaves them
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (commands[i - 1]) ++index;
    items.push_back(index++);
  }
  return items;
}

std::string to_qgc_wpl(const mission::Mission& mission, const Path& path) {
  return to_qgc_wpl(mission, path, cost::EnergyModel(mission.vehicle, mission.wind).fly(path).speeds_mps);
}

std::string to_qgc_wpl(const mission::Mission& mission, const Path& path, const std::vector<double>& speeds_mps) {
  return to_qgc_wpl(mission, path, speeds_mps, {});
}

std::string to_qgc_wpl(const mission::Mission& mission, const Path& path, const std::vector<double>& speeds_mps,
                       const WaypointFileOptions& options) {
  if (!mission.geo) throw std::invalid_argument("a Mission Planner file needs a geodetic mission");
  if (path.size() < 2) throw std::invalid_argument("a path needs a start and a goal");
  const auto& geo = *mission.geo;
  const Vec3& start = path.front();
  const double ground_z = mission.world.terrain.height_at(start.x(), start.y());
  const auto home = geo.to_geodetic({start.x(), start.y(), ground_z});
  const double home_amsl = home.alt_amsl_m;

  std::string out = "QGC WPL 110\n";
  int index = 0;
  row(out, index++, 1, kFrameGlobal, kNavWaypoint, home.lat_deg, home.lon_deg, home_amsl);
  row(out, index++, 0, kFrameRelativeAlt, kNavTakeoff, home.lat_deg, home.lon_deg, start.z() - ground_z);
  // The energy figures assume each segment's speed; without these ArduCopter
  // flies at WPNAV_SPEED. A DO_ command runs once the waypoint before it is
  // reached, so each stands before the waypoint its segment flies to.
  // Param 1 = 1: ground speed; param 3 = -1: keep throttle.
  const auto commands = speed_commands(path, speeds_mps);
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (const auto& h = commands[i - 1]) row(out, index++, 0, kFrameRelativeAlt, kDoChangeSpeed, 0, 0, 0, 1, *h, -1);
    const auto g = geo.to_geodetic(path[i]);
    const double hold = i < options.holds_s.size() ? std::round(options.holds_s[i]) : 0.0;  // whole seconds
    row(out, index++, 0, kFrameRelativeAlt, kNavWaypoint, g.lat_deg, g.lon_deg, g.alt_amsl_m - home_amsl, hold);
  }
  const auto goal = geo.to_geodetic(path.back());
  row(out, index, 0, kFrameRelativeAlt, kNavLand, goal.lat_deg, goal.lon_deg, 0.0);
  return out;
}

}  // namespace uavplan::io
