// What a mission must hold whatever it came from (a file, a DDS sample,
// code): every number in its range (parameters.hpp, limits.hpp), the
// rules that span keys, start and goal inside and clear.
#include "uavplan/mission/mission_limits.hpp"

#include <algorithm>
#include <sstream>

#include "uavplan/cost/momentum_power.hpp"
#include "uavplan/geometry/polygon.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/mission/parameters.hpp"

namespace uavplan::mission {

namespace {

[[noreturn]] void refuse(const std::string& key, const std::string& problem,
                         ErrorKind kind = ErrorKind::invalid_input) {
  throw MissionError(kind, key, problem);
}

bool outside(double v, double lo, double hi) { return !(v >= lo && v <= hi); }

// The rules that span keys (mission-file.md "Limits that span keys").
void check_cross_key_rules(const Mission& m) {
  const auto& v = m.vehicle;
  const auto& e = v.energy;
  if (e.model == EnergyModelKind::paper) {
    if (v.speed_range)
      refuse("vehicle.speed_range_mps",
             "the paper energy model flies the cruise speed only: speed_range_mps needs model: momentum");
    if (m.wind.speed_mps != 0)
      refuse("wind", "wind acts only through the momentum energy model; remove it, or use model: momentum");
  } else if (const double eta = cost::momentum_efficiency(e.momentum); !(eta > 0 && eta <= 1)) {
    std::ostringstream msg;
    msg << "the rotor efficiency derived from hover_power_w " << e.momentum.hover_power_w << " W is " << eta
        << ", outside (0, 1]: this vehicle needs " << e.momentum.hover_power_w * eta << " W of shaft power to hover "
        << "(cost-model.md 4c); give a higher hover_power_w, or efficiency";
    refuse("vehicle.energy", msg.str());
  }
  if (const auto& r = v.speed_range;
      r && !(r->min_mps >= limits::kMinSpeedMps && r->min_mps <= r->max_mps && r->max_mps <= v.airspeed_max_mps))
    refuse("vehicle.speed_range_mps", "expected [v_min, v_max] with 0.1 <= v_min <= v_max <= airspeed_max_mps (" +
                                          io::number_text(v.airspeed_max_mps) + " m/s)");
  if (!(m.band.min_m >= 0 && m.band.min_m < m.band.max_m && m.band.max_m <= limits::kMaxHeightM))
    refuse("altitude_band_m", "expected [z_min, z_max] with 0 <= z_min < z_max <= 10000");
  if (m.planner.migration.migrants >= m.planner.particles)
    refuse("planner.migration.migrants", "expected fewer migrants than particles");
}

}  // namespace

void check_planner_budget(const PlannerSettings& s) {
  if (const auto& p = parameter("planner.islands"); !p.accepts(s.islands))
    refuse("planner.islands", "expected " + expected_text(p));
  // `auto` (0) takes at most what fits (limits::max_waypoints), and never
  // fewer than 3: that much must fit.
  const double bytes = limits::swarm_bytes(s.islands, s.particles, s.waypoints > 0 ? s.waypoints : 3);
  if (bytes > limits::kMaxSwarmBytes) {
    std::ostringstream msg;
    msg << s.islands << " islands x " << s.particles << " particles x " << s.waypoints << " waypoints need about "
        << static_cast<long>(bytes / (1 << 20)) << " MiB of swarm memory; the limit is "
        << static_cast<long>(limits::kMaxSwarmBytes / (1 << 20)) << " MiB";
    refuse("planner", msg.str());
  }
}

void check_prism_limits(const world::World& w);

void check_world_limits(const world::World& w) {
  namespace L = limits;
  const auto& a = w.area;
  if (outside(a.x_max_m - a.x_min_m, 0.01, L::kMaxAreaExtentM) ||
      outside(a.y_max_m - a.y_min_m, 0.01, L::kMaxAreaExtentM) || !table::kCoordinate.contains(a.x_min_m) ||
      !table::kCoordinate.contains(a.y_min_m))
    refuse("area", "expected a positive extent of at most 50 km a side");
  if (const auto& p = parameter("area.height_m"); !p.accepts(a.height_m))
    refuse("area.height_m", "expected " + expected_text(p));
  if (a.polygon.size() > L::kMaxPolygonVertices) refuse("area", "a polygon of more than 1024 vertices");
  if (a.is_polygon())
    if (const auto why = geometry::simple_polygon_problem(a.polygon)) refuse("area", "polygon: " + *why);
  const auto& t = w.terrain;
  const auto bad_z = [](double z) {
    return outside(z, 2 * L::kMinElevationM - L::kMaxElevationM, 2 * L::kMaxElevationM);
  };
  if (t.is_flat() ? bad_z(t.flat_height())
                  : std::any_of(t.elevation_grid().z.begin(), t.elevation_grid().z.end(), bad_z))
    refuse("terrain", "an elevation outside -1000..10000 m AMSL");
  if (w.obstacles.size() > L::kMaxObstacles) refuse("obstacles", "more than 100000");
  const auto& radius = parameter("obstacles[].radius_m").range;
  const auto& height = parameter("obstacles[].height_m").range;
  const auto& severity = parameter("obstacles[].severity").range;
  const auto& x = parameter("obstacles[].x").range;
  const auto& y = parameter("obstacles[].y").range;
  for (const auto& c : w.obstacles) {
    if (!radius.contains(c.radius) || !height.contains(c.height) || !severity.contains(c.severity) ||
        !x.contains(c.center.x()) || !y.contains(c.center.y()))
      refuse("obstacles",
             "obstacle '" + c.id.substr(0, 64) + "': radius, height, severity or position outside its range");
    // A longer id would be cut on the way to another process (string<64>).
    if (c.id.size() > L::kMaxObstacleIdBytes)
      refuse("obstacles", "obstacle '" + c.id.substr(0, 64) + "...': expected an id of at most 64 bytes, got " +
                              std::to_string(c.id.size()));
  }
  check_prism_limits(w);
}

void check_prism_limits(const world::World& w) {
  namespace L = limits;
  if (w.obstacles.size() + w.prisms.size() > L::kMaxObstacles) refuse("obstacles", "more than 100000");
  const auto& height = parameter("obstacles[].height_m").range;
  const auto& severity = parameter("obstacles[].severity").range;
  const auto& x = parameter("obstacles[].x").range;
  const auto& y = parameter("obstacles[].y").range;
  for (const auto& p : w.prisms) {
    const std::string named = "building '" + p.id.substr(0, 64) + "': ";
    if (p.footprint.size() > L::kMaxPolygonVertices) refuse("obstacles", named + "more than 1024 corners");
    if (!height.contains(p.height) || !severity.contains(p.severity) || outside(p.buffer_m, 0, L::kMaxSafetyRadiusM) ||
        std::any_of(p.footprint.begin(), p.footprint.end(),
                    [&](const Vec2& v) { return !x.contains(v.x()) || !y.contains(v.y()); }))
      refuse("obstacles", named + "height, severity or a corner outside its range");
    if (const auto why = geometry::simple_polygon_problem(p.footprint)) refuse("obstacles", named + *why);
    if (p.id.size() > L::kMaxObstacleIdBytes)
      refuse("obstacles", named + "expected an id of at most 64 bytes, got " + std::to_string(p.id.size()));
  }
}

void check_settings_limits(const Mission& m) {
  for (const Parameter& p : kParameters) {
    if (!p.field.valid() || p.parent() == "area") continue;  // the world's are check_world_limits'
    if (const auto v = p.field.get(m); v && !p.holds(*v))
      refuse(std::string(p.key), "expected " + expected_text(p) + ", got " + io::number_text(*v));
  }
  check_cross_key_rules(m);
  if (m.name.size() > limits::kMaxNameBytes)
    refuse("name", "expected at most 128 bytes, got " + std::to_string(m.name.size()));
  if (!m.start.allFinite()) refuse("start", "is not finite");
  if (!m.goal.allFinite()) refuse("goal", "is not finite");
  check_planner_budget(m.planner);
}

void check_limits(const Mission& m) {
  check_world_limits(m.world);
  check_settings_limits(m);
}

namespace {
// A visit point where the start, the goal or another visit point already
// is would make a leg from a point to itself: each place is listed once.
void check_visits_apart(const Mission& m) {
  constexpr double kSamePlaceM = 0.01;
  const auto& v = m.visits.points;
  const auto named = [&](std::size_t i) {
    return "visit.points[" + std::to_string(i) + "]" + (v[i].id.empty() ? "" : " (" + io::printable(v[i].id) + ")");
  };
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string key = "visit.points[" + std::to_string(i) + "]";
    // Built by appending: GCC 12 warns (-Wrestrict, falsely) on the chained +.
    std::string where;
    if (!v[i].id.empty()) where.append("'").append(io::printable(v[i].id)).append("' ");
    where += describe_position(m, v[i].position);
    if ((v[i].position - m.start).norm() < kSamePlaceM)
      refuse(key, where + " is the start: every flight begins there; leave it out of visit.points");
    if (!m.round_trip && (v[i].position - m.goal).norm() < kSamePlaceM)
      refuse(key, where + " is the goal: the mission ends there; leave it out of visit.points");
    for (std::size_t j = 0; j < i; ++j)
      if ((v[i].position - v[j].position).norm() < kSamePlaceM)
        refuse(key, where + " is where " + named(j) +
                        " is: list each point once (visit.hold_s sets how long the vehicle stays)");
  }
}
}  // namespace

void check_mission(const Mission& m) {
  check_limits(m);
  const auto& area = m.world.area;
  const double r_safe = m.vehicle.safety_radius_m;
  // Start, goal and every visit point: inside the area, clear of trees,
  // buildings and no-fly zones (a leg must be able to end there).
  std::vector<std::pair<std::string, Vec3>> points{{"start", m.start}, {"goal", m.goal}};
  for (std::size_t i = 0; i < m.visits.points.size(); ++i)
    points.emplace_back("visit.points[" + std::to_string(i) + "]", m.visits.points[i].position);
  for (const auto& [key, p] : points) {
    const bool start = key[0] == 's';
    const ErrorKind out = start ? ErrorKind::start_outside : ErrorKind::goal_outside;
    const std::string where = describe_position(m, p);
    if (!area.contains_xy(p.x(), p.y()))
      refuse(key, where + " is outside the area" + (area.is_polygon() ? " polygon" : ""), out);
    if (p.z() < 0 || p.z() > area.height_m) {
      std::ostringstream msg;
      msg << where << " is at z = " << io::metres_text(p.z()) << " m, outside the box's altitude range [0, "
          << io::number_text(area.height_m) << "] (area.height_m, from ref_alt_m)";
      refuse(key, msg.str(), out);
    }
    // The flight starts and ends at these heights: outside the band, no
    // path could be within_band, which the plan found only after planning
    // (issue 31). Said at the key that moves them.
    if (const double agl = p.z() - m.world.terrain.height_at(p.x(), p.y());
        !(agl >= m.band.min_m && agl <= m.band.max_m)) {
      std::ostringstream msg;
      msg << "is " << io::metres_text(agl) << " m above the terrain, outside altitude_band_m ["
          << io::number_text(m.band.min_m) << ", " << io::number_text(m.band.max_m) << "]: the flight "
          << (start           ? "starts"
              : key == "goal" ? "ends"
                              : "stops")
          << " there, so no path could stay within the band; give a " << key << ".agl_m in the band, or widen it";
      refuse(std::string(key) + ".agl_m", msg.str(), out);
    }
    // On the safety circle counts too: every check wants clearance > 0, so
    // no path could end there (issue 28: accepted, then "no route exists").
    const ErrorKind occupied = start ? ErrorKind::start_occupied : ErrorKind::goal_occupied;
    for (const world::Cylinder& c : m.world.obstacles) {
      const double d = (p.head<2>() - c.center).norm();
      if (d <= c.radius + r_safe && p.z() < c.top_z())
        refuse(key,
               where + (d < c.radius + r_safe ? " is inside" : " is exactly on") + " the safety circle of obstacle '" +
                   c.id + "' (" + io::number_text(c.radius + r_safe) +
                   " m, r + r_safe, from its centre, under its top): no path can keep clear of it there; move it out",
               occupied);
    }
    for (const world::Prism& b : m.world.prisms) {
      const double keep = r_safe + b.buffer_m;
      if (world::footprint_distance(b.footprint, p.head<2>(), p.head<2>()) > keep || p.z() >= b.top_z()) continue;
      if (b.no_fly)
        refuse(key,
               where + " is inside no-fly zone '" + b.id + "' or its margin (" + io::number_text(keep) +
                   " m): no flight may go there; move it out or the zone away",
               occupied);
      refuse(key,
             where + " is within the safety radius (" + io::number_text(r_safe) + " m) of building '" + b.id +
                 "', under its roof: no path can keep clear of it there; move it out",
             occupied);
    }
  }
  if (m.round_trip && m.visits.points.empty())
    refuse("goal", "is start (a round trip) but the mission visits no points: add visit.points");
  check_visits_apart(m);
  if (!m.round_trip && (m.goal - m.start).norm() < 0.01)
    refuse("goal", describe_position(m, m.goal) + " is the start: a path from a point to itself is nothing to plan" +
                       " (for a round trip, say goal: start and the points to visit)");
}

void validate_mission(const Mission& m, const std::string& origin) {
  try {
    check_mission(m);
  } catch (const MissionError& e) {
    throw e.located(origin);
  }
}

}  // namespace uavplan::mission
