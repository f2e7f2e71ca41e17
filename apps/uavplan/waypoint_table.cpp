#include "waypoint_table.hpp"

#include <cmath>
#include <cstdio>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/io/gis_layers.hpp"

namespace uavplan::cli {

std::vector<WaypointRow> waypoint_table(const mission::Mission& m, const Path& path, const std::vector<double>& speeds,
                                        const std::vector<double>& holds_s) {
  std::vector<WaypointRow> rows;
  if (path.size() < 2) return rows;
  // The times of the flight every other figure is of (ArduCopter's, by
  // default): the table summed 4c's trapezoid legs, 20.8 s against the
  // terminal's 22.4 s (issue 31, a newcomer's read).
  const auto flight = cost::CostModel(m).breakdown(path, speeds, holds_s);
  const auto& terrain = m.world.terrain;
  const double home_ground = terrain.height_at(path.front().x(), path.front().y());
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Vec3& p = path[i];
    WaypointRow row;
    row.name = io::waypoint_name(i, path.size());
    row.enu = p;
    if (m.geo) row.geo = m.geo->to_geodetic(p);
    row.agl_m = p.z() - terrain.height_at(p.x(), p.y());
    row.above_home_m = p.z() - home_ground;
    if (i > 0) {
      const WaypointRow& before = rows.back();
      row.leg_m = (p - path[i - 1]).norm();
      row.leg_speed_mps = flight.speeds_mps[i - 1];
      row.leg_s = flight.leg_time_s[i - 1];
      row.distance_m = before.distance_m + row.leg_m;
      row.time_s = before.time_s + row.leg_s;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string length_as_flown(const Path& path, double flown_m) {
  const double straight = polyline_length(path);
  char text[96];
  if (std::isfinite(flown_m) && std::abs(straight - flown_m) >= 0.01)
    std::snprintf(text, sizeof text, "%.2f m as flown (%.2f m through the waypoints)", flown_m, straight);
  else
    std::snprintf(text, sizeof text, "%.2f m", flown_m);
  return text;
}

}  // namespace uavplan::cli
