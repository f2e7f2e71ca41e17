#include "validation.hpp"
#include "convert.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <type_traits>
#include <utility>

#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/mission/parameters.hpp"
#include "uavplan/world/terrain.hpp"

namespace uavplan::dds {

// A mission the loader accepts must fit in a sample, and the other way round.
static_assert(msg::MAX_OBSTACLES == mission::limits::kMaxObstacles);
static_assert(msg::MAX_POLYGON_VERTICES == mission::limits::kMaxPolygonVertices);
static_assert(msg::MAX_TERRAIN_CELLS == mission::limits::kMaxTerrainCells);

namespace {
constexpr bool top_is(const char* key, unsigned long bound) {
  return mission::parameter(key).range.hi == static_cast<double>(bound);
}
// The N of a string<N> member.
template <class Text>
constexpr std::size_t kBound = std::remove_cvref_t<Text>::max_size;
}  // namespace
static_assert(top_is("planner.waypoints", msg::MAX_WAYPOINTS));
static_assert(top_is("planner.particles", msg::MAX_PARTICLES));
static_assert(top_is("planner.iterations", msg::MAX_ITERATIONS));
static_assert(top_is("planner.migration.migrants", msg::MAX_MIGRANTS));
static_assert(kBound<decltype(std::declval<msg::Obstacle&>().id())> == mission::limits::kMaxObstacleIdBytes);
static_assert(kBound<decltype(std::declval<msg::WorldData&>().name())> == mission::limits::kMaxNameBytes);
static_assert(kBound<decltype(std::declval<msg::PlanRequest&>().mission_name())> == mission::limits::kMaxNameBytes);

namespace {

std::optional<Rejection> reject(msg::ErrorCode code, const std::string& what) { return Rejection{code, what}; }
std::optional<Rejection> invalid(const std::string& what) { return reject(msg::INVALID_REQUEST, what); }

bool finite(double v) { return std::isfinite(v); }
bool positive(double v) { return std::isfinite(v) && v > 0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0; }

}  // namespace

std::optional<Rejection> check_world(const msg::WorldData& w) {
  // The extent is check_world_limits' (below): a field west or south of
  // its ENU origin has a negative x_max or y_max.
  if (!finite(w.x_min_m()) || !finite(w.y_min_m()) || !finite(w.x_max_m()) || !finite(w.y_max_m()) ||
      !positive(w.height_m()))
    return invalid("world: the box's corners must be finite and its height positive");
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
  if (w.obstacles().size() + w.prisms().size() > msg::MAX_OBSTACLES)
    return invalid("world: " + std::to_string(w.prisms().size()) + " buildings and no-fly zones beside " +
                   std::to_string(w.obstacles().size()) + " obstacles, more than " +
                   std::to_string(msg::MAX_OBSTACLES) + " in all");
  for (const auto& p : w.prisms()) {
    if (str(p.id()).empty() || !ids.insert(str(p.id())).second || !io::is_printable(str(p.id())))
      return invalid("world.prisms: id '" + io::printable(str(p.id())) + "' is empty, used twice or not printable");
    if (p.footprint().size() < msg::MIN_POLYGON_VERTICES || p.footprint().size() > msg::MAX_POLYGON_VERTICES)
      return invalid("world.prisms[" + str(p.id()) + "]: expected 3 to MAX_POLYGON_VERTICES corners");
    for (const auto& v : p.footprint())
      if (!finite(v.x()) || !finite(v.y())) return invalid("world.prisms[" + str(p.id()) + "]: a corner is not finite");
    if (!positive(p.height_m()) || !non_negative(p.severity()) || !non_negative(p.buffer_m()))
      return invalid("world.prisms[" + str(p.id()) + "]: expected positive height, severity and buffer >= 0");
  }
  // Then the mission file's physical limits, on the world as the core sees it.
  mission::Mission m;
  world_from_msg(w, m);
  try {
    mission::check_world_limits(m.world);
  } catch (const mission::MissionError& e) {
    return invalid("world: " + std::string(e.what()));
  }
  return std::nullopt;
}

std::optional<Rejection> check_request(const msg::PlanRequest& r) {
  if (str(r.request_id()).empty() || str(r.client_id()).empty())
    return invalid("request_id and client_id must not be empty");
  // They reach every service's log: no control characters (io/printable.hpp).
  if (!io::is_printable(str(r.request_id())) || !io::is_printable(str(r.client_id())))
    return invalid("request_id and client_id must be printable UTF-8 (got '" + io::printable(str(r.request_id())) +
                   "', '" + io::printable(str(r.client_id())) + "')");
  if (r.vehicle().energy().model() != msg::ENERGY_MOMENTUM && r.vehicle().energy().model() != msg::ENERGY_PAPER)
    return invalid("vehicle.energy.model: expected momentum or paper");
  const auto& p = r.planner();
  // `auto` (0) is the estimator's to resolve: it computes the routes once for the request.
  if (r.islands() > mission::parameter("planner.islands").range.hi)
    return invalid("islands: expected 0 (all the pool has) or up to the mission file's planner.islands");
  if (!(r.max_queue_s() >= 0 && r.max_queue_s() <= 86400)) return invalid("max_queue_s: expected 0..86400 s");
  if (p.params().size() > msg::MAX_PARAMS) return invalid("planner.params: more than 32");
  for (const auto& param : p.params())
    if (str(param.name()).empty() || !finite(param.value()))
      return invalid("planner.params: '" + str(param.name()) + "' is not a finite number");
  // Every number the mission file has, in the range the mission file gives
  // it (parameters.hpp): what plans in process is accepted here, and only that.
  // (One island here: the estimator checks the swarm budget for all of them.)
  try {
    mission::check_settings_limits(mission_from_request(r, msg::WorldData{}, 1));
  } catch (const mission::MissionError& e) {
    return invalid(e.what());
  }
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

static_assert(msg::MAX_VISIT_POINTS == mission::limits::kMaxVisitPoints);

std::optional<Rejection> check_mission_request(const msg::MissionRequest& r) {
  if (r.visits().empty() || r.visits().size() > msg::MAX_VISIT_POINTS)
    return invalid("mission: expected 1 to MAX_VISIT_POINTS visit points, got " + std::to_string(r.visits().size()));
  if (r.order() != msg::ORDER_GIVEN && r.order() != msg::ORDER_BEST) return invalid("mission: unknown order");
  if (r.sorties() != msg::SORTIES_ONE && r.sorties() != msg::SORTIES_AUTO) return invalid("mission: unknown sorties");
  if (!mission::parameter("visit.hold_s").range.contains(r.hold_s()))
    return invalid("mission: hold_s outside " + mission::expected_text(mission::parameter("visit.hold_s")));
  const auto& x = mission::parameter("visit.points[].x").range;
  const auto& y = mission::parameter("visit.points[].y").range;
  std::set<std::string> ids;
  for (const auto& v : r.visits()) {
    const std::string id = str(v.id());
    if (id.empty() || !ids.insert(id).second || !io::is_printable(id))
      return invalid("mission.visits: id '" + io::printable(id) + "' is empty, used twice or not printable");
    if (!x.contains(v.position().x()) || !y.contains(v.position().y()) || !std::isfinite(v.position().z()))
      return invalid("mission.visits[" + id + "]: a position not finite or more than 100 km out");
  }
  return std::nullopt;
}

std::optional<Rejection> check_mission_result(const msg::MissionResult& r, std::size_t points) {
  const std::size_t nodes = points + 2;
  if (r.legs().size() > nodes * nodes) return invalid("mission result: more legs than the tour has pairs");
  if (r.order().size() > points) return invalid("mission result: more points in the order than the mission has");
  for (const auto& leg : r.legs())
    if (leg.from_node() >= nodes || leg.to_node() >= nodes || leg.from_node() == leg.to_node())
      return invalid("mission result: a leg between nodes the mission does not have");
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

std::optional<Rejection> check_comparison_report(const msg::ComparisonReport& r) {
  if (!positive(r.budget_s()) || r.budget_s() > mission::limits::kMaxDeadlineS)
    return invalid("comparison: the budget must be in (0, 86400] s");
  if (!non_negative(r.margin_m())) return invalid("comparison: the margin must be finite and not negative");
  for (std::size_t b = 0; b < planning::kBaselineAlgorithms.size(); ++b)
    for (const bool widened : {false, true}) {
      const msg::PlannerFigures& f = baseline_figures(r, b, widened);
      const std::string algorithm = str(f.algorithm()), expected = planning::kBaselineAlgorithms[b];
      // Informed RRT* and BIT* may be absent (an older comparator); RRT* in the world never.
      const bool absent = algorithm.empty() && f.waypoints().empty() && (b > 0 || widened);
      if (!absent && algorithm != expected)
        return invalid("comparison: the " + expected + (widened ? " with the margin" : "") + " side says '" +
                       io::printable(algorithm) + "'");
      if (!f.speeds().empty() && f.speeds().size() + 1 != f.waypoints().size())
        return invalid("comparison: the " + expected + " side has " + std::to_string(f.speeds().size()) +
                       " speeds for " + std::to_string(f.waypoints().size()) + " waypoints");
      for (const auto& p : f.waypoints())
        if (!finite(p.x()) || !finite(p.y()) || !finite(p.z()))
          return invalid("comparison: the " + expected + " side has a non-finite waypoint");
    }
  return std::nullopt;
}

}  // namespace uavplan::dds
