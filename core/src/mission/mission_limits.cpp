// What a mission must hold whatever it came from (a file, a DDS sample,
// code): every number in its range (parameters.hpp, limits.hpp), the
// rules that span keys, start and goal inside and clear.
#include "uavplan/mission/mission_limits.hpp"

#include <algorithm>
#include <sstream>

#include "uavplan/cost/momentum_power.hpp"
#include "uavplan/geometry/polygon.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/mission/parameters.hpp"

namespace uavplan::mission {

std::optional<std::string> planner_budget_problem(const PlannerSettings& s) {
  if (const auto& p = parameter("planner.islands"); !p.accepts(s.islands))
    return "islands: expected " + expected_text(p);
  const double bytes = limits::swarm_bytes(s.islands, s.particles, s.waypoints > 0 ? s.waypoints : 64);
  if (bytes > limits::kMaxSwarmBytes) {
    std::ostringstream msg;
    msg << s.islands << " islands x " << s.particles << " particles x " << s.waypoints << " waypoints need about "
        << static_cast<long>(bytes / (1 << 20)) << " MiB of swarm memory; the limit is "
        << static_cast<long>(limits::kMaxSwarmBytes / (1 << 20)) << " MiB";
    return msg.str();
  }
  return std::nullopt;
}

std::optional<std::string> world_limits_problem(const world::World& w) {
  namespace L = limits;
  const auto& a = w.area;
  const auto bad = [](double v, double lo, double hi) { return !(v >= lo && v <= hi); };
  if (bad(a.x_max_m - a.x_min_m, 0.01, L::kMaxAreaExtentM) || bad(a.y_max_m - a.y_min_m, 0.01, L::kMaxAreaExtentM) ||
      !table::kCoordinate.contains(a.x_min_m) || !table::kCoordinate.contains(a.y_min_m))
    return "area: expected a positive extent of at most 50 km a side";
  if (const auto& p = parameter("area.height_m"); !p.accepts(a.height_m))
    return "area.height_m: expected " + expected_text(p);
  if (a.polygon.size() > L::kMaxPolygonVertices) return "area polygon: more than 1024 vertices";
  if (a.is_polygon())
    if (const auto why = geometry::simple_polygon_problem(a.polygon)) return "area polygon: " + *why;
  const auto& t = w.terrain;
  if (t.is_flat() ? bad(t.flat_height(), 2 * L::kMinElevationM - L::kMaxElevationM, 2 * L::kMaxElevationM)
                  : std::any_of(t.elevation_grid().z.begin(), t.elevation_grid().z.end(), [&](double z) {
                      return bad(z, 2 * L::kMinElevationM - L::kMaxElevationM, 2 * L::kMaxElevationM);
                    }))
    return "terrain: an elevation outside -1000..10000 m AMSL";
  if (w.obstacles.size() > L::kMaxObstacles) return "obstacles: more than 100000";
  const auto& radius = parameter("obstacles[].radius_m").range;
  const auto& height = parameter("obstacles[].height_m").range;
  const auto& severity = parameter("obstacles[].severity").range;
  const auto& x = parameter("obstacles[].x").range;
  const auto& y = parameter("obstacles[].y").range;
  for (const auto& c : w.obstacles) {
    if (!radius.contains(c.radius) || !height.contains(c.height) || !severity.contains(c.severity) ||
        !x.contains(c.center.x()) || !y.contains(c.center.y()))
      return "obstacle '" + c.id.substr(0, 64) + "': radius, height, severity or position outside its range";
    // A longer id would be cut on the way to another process (string<64>).
    if (c.id.size() > L::kMaxObstacleIdBytes)
      return "obstacle '" + c.id.substr(0, 64) + "...': an id of at most 64 bytes, got " + std::to_string(c.id.size());
  }
  return std::nullopt;
}

namespace {
// The rules that span keys (mission-file.md "Limits that span keys").
std::optional<std::string> cross_key_problem(const Mission& m) {
  const auto& v = m.vehicle;
  const auto& e = v.energy;
  if (v.speed_range &&
      !(v.speed_range->min_mps >= limits::kMinSpeedMps && v.speed_range->min_mps <= v.speed_range->max_mps &&
        v.speed_range->max_mps <= v.airspeed_max_mps))
    return "vehicle.speed_range_mps: expected 0.1 <= v_min <= v_max <= airspeed_max_mps";
  if (e.model == EnergyModelKind::paper) {
    if (v.speed_range) return "vehicle.speed_range_mps: needs model: momentum";
    if (m.wind.speed_mps != 0) return "wind: needs model: momentum";
  } else if (const double eta = cost::momentum_efficiency(e.momentum); !(eta > 0 && eta <= 1)) {
    return "vehicle.energy: the rotor efficiency eta is outside (0, 1]";
  }
  if (!(m.band.min_m >= 0 && m.band.min_m < m.band.max_m && m.band.max_m <= limits::kMaxHeightM))
    return "altitude band: expected 0 <= z_min < z_max <= 10000";
  if (m.planner.migration.migrants >= m.planner.particles)
    return "planner.migration.migrants: expected fewer migrants than particles";
  return std::nullopt;
}
}  // namespace

std::optional<std::string> settings_limits_problem(const Mission& m) {
  for (const Parameter& p : kParameters) {
    if (!p.field.valid() || p.parent() == "area") continue;  // the world's are world_limits_problem's
    if (const auto v = p.field.get(m); v && !p.holds(*v))
      return std::string(p.key) + ": expected " + expected_text(p) + ", got " + io::number_text(*v);
  }
  if (auto why = cross_key_problem(m)) return why;
  if (m.name.size() > limits::kMaxNameBytes)
    return "name: expected at most 128 bytes, got " + std::to_string(m.name.size());
  for (const Vec3& p : {m.start, m.goal})
    if (!p.allFinite()) return "start and goal must be finite";
  return planner_budget_problem(m.planner);
}

std::optional<std::string> limits_problem(const Mission& m) {
  if (auto why = world_limits_problem(m.world)) return why;
  return settings_limits_problem(m);
}

void validate_mission(const Mission& m, const std::string& origin) {
  const auto fail = [&](const std::string& what) { throw MissionError(origin + ": " + what); };
  if (const auto why = limits_problem(m)) fail(*why);
  const auto& area = m.world.area;
  const double r_safe = m.vehicle.safety_radius_m;
  for (const auto& [key, p] : {std::pair{"start", m.start}, std::pair{"goal", m.goal}}) {
    const std::string where = describe_position(m, p);
    if (!area.contains_xy(p.x(), p.y()))
      fail(std::string(key) + ": " + where + " is outside the area" + (area.is_polygon() ? " polygon" : ""));
    if (p.z() < 0 || p.z() > area.height_m) {
      std::ostringstream msg;
      msg << key << ": " << where << " is at z = " << io::number_text(p.z())
          << " m, outside the box's altitude range [0, " << io::number_text(area.height_m)
          << "] (area.height_m, from ref_alt_m)";
      fail(msg.str());
    }
    for (const world::Cylinder& c : m.world.obstacles) {
      const double d = (p.head<2>() - c.center).norm();
      if (d < c.radius + r_safe && p.z() < c.top_z())
        fail(std::string(key) + ": " + where + " is inside obstacle '" + c.id + "' (within " +
             io::number_text(c.radius + r_safe) + " m of its centre and under its top)");
    }
  }
  if (const auto why = planner_budget_problem(m.planner)) fail("planner: " + *why);
}

}  // namespace uavplan::mission
