#include "validation.hpp"
#include "convert.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/world/terrain.hpp"

namespace uavplan::dds {

// A world the loader accepts must fit in a sample, and the other way round.
static_assert(msg::MAX_OBSTACLES == mission::limits::kMaxObstacles);
static_assert(msg::MAX_POLYGON_VERTICES == mission::limits::kMaxPolygonVertices);
static_assert(msg::MAX_TERRAIN_CELLS == mission::limits::kMaxTerrainCells);

namespace {

std::optional<Rejection> reject(msg::ErrorCode code, const std::string& what) { return Rejection{code, what}; }
std::optional<Rejection> invalid(const std::string& what) { return reject(msg::INVALID_REQUEST, what); }

bool finite(double v) { return std::isfinite(v); }
bool positive(double v) { return std::isfinite(v) && v > 0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0; }

}  // namespace

std::optional<Rejection> check_world(const msg::WorldData& w) {
  if (!positive(w.width_m()) || !positive(w.depth_m()) || !positive(w.height_m()))
    return invalid("world: width, depth and height must be positive and finite");
  if (w.geo().valid() && (!finite(w.geo().lat0_deg()) || !finite(w.geo().lon0_deg()) || !finite(w.geo().ref_alt_m()) ||
                          std::abs(w.geo().lat0_deg()) > 90 || std::abs(w.geo().lon0_deg()) > 180))
    return invalid("world.geo: expected a finite lat/lon origin");
  const auto& t = w.terrain();
  if (!finite(t.flat_z())) return invalid("world.terrain.flat_z is not finite");
  if (t.cols() != 0) {
    const auto cells = static_cast<unsigned long long>(t.cols()) * t.rows();
    if (cells > msg::MAX_TERRAIN_CELLS) return invalid("world.terrain: more than MAX_TERRAIN_CELLS cells");
    if (t.z().size() != cells)
      return invalid("world.terrain: z has " + std::to_string(t.z().size()) + " values, expected cols x rows");
    if (!positive(t.cell_size()) || !finite(t.x0()) || !finite(t.y0()))
      return invalid("world.terrain: bad grid geometry");
    for (double z : t.z())
      if (!finite(z)) return invalid("world.terrain: a height is not finite");
  }
  if (w.obstacles().size() > msg::MAX_OBSTACLES)
    return invalid("world: " + std::to_string(w.obstacles().size()) + " obstacles, more than " +
                   std::to_string(msg::MAX_OBSTACLES));
  if (w.polygon().size() > msg::MAX_POLYGON_VERTICES) return invalid("world.polygon: more than MAX_POLYGON_VERTICES");
  for (const auto& v : w.polygon())
    if (!finite(v.x()) || !finite(v.y())) return invalid("world.polygon: a vertex is not finite");
  std::set<std::string> ids;
  for (const auto& o : w.obstacles()) {
    if (str(o.id()).empty() || !ids.insert(str(o.id())).second || !io::is_printable(str(o.id())))
      return invalid("world.obstacles: id '" + io::printable(str(o.id())) + "' is empty, used twice or not printable");
    if (!finite(o.x()) || !finite(o.y()) || !positive(o.radius_m()) || !positive(o.height_m()) ||
        !non_negative(o.severity()))
      return invalid("world.obstacles[" + str(o.id()) +
                     "]: expected finite x, y, positive radius and height, severity >= 0");
  }
  // Then the mission file's physical limits, on the world as the core sees it.
  mission::Mission m;
  world_from_msg(w, m);
  if (const auto why = mission::world_limits_problem(m.world)) return invalid("world: " + *why);
  return std::nullopt;
}

std::optional<Rejection> check_request(const msg::PlanRequest& r) {
  if (str(r.request_id()).empty() || str(r.client_id()).empty())
    return invalid("request_id and client_id must not be empty");
  // They reach every service's log: no control characters (io/printable.hpp).
  if (!io::is_printable(str(r.request_id())) || !io::is_printable(str(r.client_id())))
    return invalid("request_id and client_id must be printable UTF-8 (got '" + io::printable(str(r.request_id())) +
                   "', '" + io::printable(str(r.client_id())) + "')");
  for (const auto* p : {&r.start(), &r.goal()})
    if (!finite(p->x()) || !finite(p->y()) || !finite(p->z())) return invalid("start and goal must be finite");
  if (!non_negative(r.band_min_m()) || !finite(r.band_max_m()) || r.band_max_m() <= r.band_min_m())
    return invalid("altitude band: expected 0 <= min < max");
  if (r.task_samples_per_segment() < 1 || r.task_samples_per_segment() > 1000)
    return invalid("task_samples_per_segment: expected 1..1000");
  const auto& v = r.vehicle();
  const auto& e = v.energy();
  if (e.model() != msg::ENERGY_MOMENTUM && e.model() != msg::ENERGY_PAPER)
    return invalid("vehicle.energy.model: expected momentum or paper");
  if (!non_negative(v.safety_radius_m()) || !positive(v.cruise_speed_mps()) || !non_negative(e.p_hover_w()) ||
      !non_negative(e.alpha()) || !non_negative(e.beta()) || !positive(e.e_max_j()) || !positive(e.dt_s()))
    return invalid("vehicle: expected finite, non-negative values (speed, e_max, dt positive)");
  for (double x :
       {v.speed_min_mps(),    v.speed_max_mps(),    v.accel_max_mps2(), v.climb_max_mps(),       v.descent_max_mps(),
        v.airspeed_max_mps(), v.warn_clearance_m(), v.wp_radius_m(),    v.acceptance_radius_m(), e.reserve(),
        e.mass_kg(),          e.rotor_radius_m(),   e.drag_area_m2(),   e.profile_power_w(),     e.tip_speed_mps(),
        e.induced_factor(),   e.hover_power_w(),    e.efficiency(),     e.avionics_w(),          e.air_density(),
        r.wind().speed_mps(), r.wind().from_deg()})
    if (!finite(x)) return invalid("vehicle and wind: expected finite values");
  // The ranges themselves are the mission file's (mission::limits_problem, checked on admission).
  const auto& w = r.weights();
  if (!non_negative(w.range()) || !non_negative(w.safe()) || !non_negative(w.task()) || !non_negative(w.energy()))
    return invalid("weights: expected finite, non-negative values");
  const auto& p = r.planner();
  if (p.waypoints() > msg::MAX_WAYPOINTS) return invalid("planner.waypoints: expected 0 (auto) or 1..64");
  if (p.particles() < 2 || p.particles() > msg::MAX_PARTICLES) return invalid("planner.particles: expected 2..10000");
  if (p.iterations() < 1 || p.iterations() > msg::MAX_ITERATIONS)
    return invalid("planner.iterations: expected 1..1000000");
  if (p.migration_interval() < 1) return invalid("planner.migration_interval: expected >= 1");
  if (p.migrants() >= p.particles() || p.migrants() > msg::MAX_MIGRANTS)
    return invalid("planner.migrants: expected fewer than particles (and <= 256)");
  if (p.migration_timeout_ms() > 3600000) return invalid("planner.migration_timeout_ms: expected <= 3600000");
  if (p.params().size() > msg::MAX_PARAMS) return invalid("planner.params: more than 32");
  for (const auto& param : p.params())
    if (str(param.name()).empty() || !finite(param.value()))
      return invalid("planner.params: '" + str(param.name()) + "' is not a finite number");
  if (!positive(r.deadline_s()) || r.deadline_s() > 86400)
    return invalid("deadline_s: expected a positive number of seconds (<= 86400)");
  return std::nullopt;
}

std::optional<Rejection> check_assignment(const msg::PlanAssignment& a) {
  if (auto bad = check_request(a.request())) return bad;
  if (a.request().planner().waypoints() < 1) return invalid("assignment: the estimator resolves the waypoints");
  if (auto bad = check_world(a.world())) return bad;
  if (!non_negative(a.margin_m()) || a.margin_m() > 1000) return invalid("assignment: margin_m out of range");
  if (a.routes().size() > 16) return invalid("assignment: more than 16 seeding routes");
  for (const auto& route : a.routes()) {
    if (route.polyline().size() < 2 || route.polyline().size() > msg::MAX_PATH_POINTS)
      return invalid("assignment: a seeding route needs 2..4096 points");
    for (const auto& q : route.polyline())
      if (!finite(q.x()) || !finite(q.y()) || !finite(q.z())) return invalid("assignment: a route point is not finite");
  }
  return std::nullopt;
}

std::optional<Rejection> check_endpoints(const msg::PlanRequest& r, const msg::WorldData& w) {
  mission::Mission m;
  world_from_msg(w, m);
  const auto inside = [&](const msg::Point3& p) {
    return m.world.area.contains_xy(p.x(), p.y()) && p.z() >= 0 && p.z() <= w.height_m();
  };
  if (!inside(r.start())) return reject(msg::START_OUTSIDE_MAP, "start is outside the area");
  if (!inside(r.goal())) return reject(msg::GOAL_OUTSIDE_MAP, "goal is outside the area");
  // Terrain heights the same way the cost model sees them.
  world::Terrain terrain = world::Terrain::flat(w.terrain().flat_z());
  if (w.terrain().cols() != 0) {
    world::ElevationGrid g;
    g.cols = static_cast<int>(w.terrain().cols());
    g.rows = static_cast<int>(w.terrain().rows());
    g.x0 = w.terrain().x0();
    g.y0 = w.terrain().y0();
    g.cell_size = w.terrain().cell_size();
    g.z = w.terrain().z();
    terrain = world::Terrain::grid(std::move(g));
  }
  const double r_safe = r.vehicle().safety_radius_m();
  const auto occupied = [&](const msg::Point3& p) -> std::optional<std::string> {
    if (p.z() <= terrain.height_at(p.x(), p.y())) return std::string("on or below the terrain");
    for (const auto& o : w.obstacles()) {
      const double top = terrain.height_at(o.x(), o.y()) + o.height_m();
      if (std::hypot(p.x() - o.x(), p.y() - o.y()) < o.radius_m() + r_safe && p.z() < top)
        return "inside obstacle '" + str(o.id()) + "'";
    }
    return std::nullopt;
  };
  if (auto why = occupied(r.start())) return reject(msg::START_OCCUPIED, "start is " + *why);
  if (auto why = occupied(r.goal())) return reject(msg::GOAL_OCCUPIED, "goal is " + *why);
  return std::nullopt;
}

std::optional<Rejection> check_migrants(const msg::MigrantBatch& b, std::size_t dimension, std::size_t islands) {
  if (b.to_island() >= islands || b.from_island() >= islands) return invalid("migrants: island index out of range");
  if (b.migrants().size() > msg::MAX_MIGRANTS) return invalid("migrants: more than 256");
  for (const auto& m : b.migrants())
    if (m.x().size() != dimension || std::isnan(m.cost())) return invalid("migrants: wrong dimension or NaN cost");
  return std::nullopt;
}

std::optional<Rejection> check_candidate(const msg::IslandCandidate& c, std::size_t dimension) {
  if (c.x().size() != dimension) return invalid("candidate: wrong dimension");
  for (double v : c.x())
    if (!finite(v)) return invalid("candidate: non-finite coordinate");
  if (c.convergence().size() > msg::MAX_ITERATIONS) return invalid("candidate: convergence longer than MAX_ITERATIONS");
  return std::nullopt;
}

}  // namespace uavplan::dds
