#include "convert.hpp"

#include <stdexcept>

#include <algorithm>
#include <cstring>

namespace uavplan::dds {

msg::WorldData world_to_msg(const mission::Mission& m) {
  msg::WorldData w;
  w.name(m.name);
  w.x_max_m(m.world.area.x_max_m);
  w.y_max_m(m.world.area.y_max_m);
  w.height_m(m.world.area.height_m);
  w.x_min_m(m.world.area.x_min_m);
  w.y_min_m(m.world.area.y_min_m);
  for (const Vec2& v : m.world.area.polygon) {
    msg::Point2 q;
    q.x(v.x());
    q.y(v.y());
    w.polygon().push_back(q);
  }
  msg::GeoReference geo;
  geo.valid(m.geo.has_value());
  if (m.geo) {
    geo.lat0_deg(m.geo->origin_lat_deg());
    geo.lon0_deg(m.geo->origin_lon_deg());
    geo.ref_alt_m(m.geo->ref_alt_m());
  }
  w.geo(geo);
  msg::TerrainData t;
  const auto& terrain = m.world.terrain;
  t.flat_z(terrain.flat_height());
  if (!terrain.is_flat()) {
    const auto& g = terrain.elevation_grid();
    t.cols(static_cast<uint32_t>(g.cols));
    t.rows(static_cast<uint32_t>(g.rows));
    t.x0(g.x0);
    t.y0(g.y0);
    t.cell_size(g.cell_size);
    t.z(g.z);
  }
  w.terrain(t);
  for (const auto& c : m.world.obstacles) {
    msg::Obstacle o;
    o.id(c.id);
    o.x(c.center.x());
    o.y(c.center.y());
    o.radius_m(c.radius);
    o.height_m(c.height);
    o.severity(c.severity);
    w.obstacles().push_back(o);
  }
  for (const auto& b : m.world.prisms) {
    msg::PrismData p;
    p.id(b.id);
    for (const Vec2& v : b.footprint) {
      msg::Point2 q;
      q.x(v.x());
      q.y(v.y());
      p.footprint().push_back(q);
    }
    p.height_m(b.height);
    p.severity(b.severity);
    p.buffer_m(b.buffer_m);
    p.no_fly(b.no_fly);
    w.prisms().push_back(std::move(p));
  }

  return w;
}

void world_from_msg(const msg::WorldData& w, mission::Mission& m) {
  m.name = str(w.name());
  m.world.area = {.x_min_m = w.x_min_m(),
                  .y_min_m = w.y_min_m(),
                  .x_max_m = w.x_max_m(),
                  .y_max_m = w.y_max_m(),
                  .height_m = w.height_m(),
                  .polygon = {}};
  for (const auto& v : w.polygon()) m.world.area.polygon.emplace_back(v.x(), v.y());
  if (w.geo().valid()) {
    m.geo.emplace(w.geo().lat0_deg(), w.geo().lon0_deg(), w.geo().ref_alt_m());
    m.frame = mission::Frame::geodetic;
  } else {
    m.geo.reset();
    m.frame = mission::Frame::enu;
  }
  const auto& t = w.terrain();
  if (t.cols() == 0) {
    m.world.terrain = world::Terrain::flat(t.flat_z());
  } else {
    world::ElevationGrid g;
    g.cols = static_cast<int>(t.cols());
    g.rows = static_cast<int>(t.rows());
    g.x0 = t.x0();
    g.y0 = t.y0();
    g.cell_size = t.cell_size();
    g.z = t.z();
    m.world.terrain = world::Terrain::grid(std::move(g));
  }
  m.world.obstacles.clear();
  for (const auto& o : w.obstacles()) {
    world::Cylinder c;
    c.id = str(o.id());
    c.center = {o.x(), o.y()};
    c.radius = o.radius_m();
    c.height = o.height_m();
    c.severity = o.severity();
    m.world.obstacles.push_back(c);
  }
  m.world.prisms.clear();
  for (const auto& p : w.prisms()) {
    world::Prism b;
    b.id = str(p.id());
    for (const auto& v : p.footprint()) b.footprint.emplace_back(v.x(), v.y());
    b.footprint = world::normalized_footprint(std::move(b.footprint));
    b.height = p.height_m();
    b.severity = p.severity();
    b.buffer_m = p.buffer_m();
    b.no_fly = p.no_fly();
    m.world.prisms.push_back(std::move(b));
  }
  m.world.settle_obstacles_on_terrain();
}

msg::VehicleData vehicle_to_msg(const mission::Vehicle& v) {
  msg::VehicleData d;
  d.safety_radius_m(v.safety_radius_m);
  d.cruise_speed_mps(v.cruise_speed_mps);
  d.speed_range_given(v.speed_range.has_value());
  if (v.speed_range) {
    d.speed_min_mps(v.speed_range->min_mps);
    d.speed_max_mps(v.speed_range->max_mps);
  }
  d.accel_max_mps2(v.accel_max_mps2);
  d.climb_max_mps(v.climb_max_mps);
  d.descent_max_mps(v.descent_max_mps);
  d.airspeed_max_mps(v.airspeed_max_mps);
  d.warn_clearance_m(v.warn_clearance_m);
  d.wp_radius_m(v.wp_radius_m);
  d.acceptance_radius_m(v.acceptance_radius_m);
  d.autopilot(v.autopilot == mission::Autopilot::trapezoid ? msg::AUTOPILOT_TRAPEZOID : msg::AUTOPILOT_ARDUCOPTER);
  d.jerk_max_mps3(v.jerk_max_mps3);
  d.accel_corner_mps2(v.accel_corner_mps2);
  d.accel_z_max_mps2(v.accel_z_max_mps2);
  d.tilt_max_deg(v.tilt_max_deg);
  const auto& e = v.energy;
  const auto& mo = e.momentum;
  msg::EnergyData en;
  en.model(e.model == mission::EnergyModelKind::paper ? msg::ENERGY_PAPER : msg::ENERGY_MOMENTUM);
  en.e_max_j(e.e_max_j);
  en.reserve(e.reserve);
  en.p_hover_w(e.p_hover_w);
  en.alpha(e.alpha);
  en.beta(e.beta);
  en.dt_s(e.dt_s);
  en.mass_kg(mo.mass_kg);
  en.rotors(static_cast<uint32_t>(mo.rotors));
  en.rotor_radius_m(mo.rotor_radius_m);
  en.drag_area_m2(mo.drag_area_m2);
  en.profile_power_w(mo.profile_power_w);
  en.tip_speed_mps(mo.tip_speed_mps);
  en.induced_factor(mo.induced_factor);
  en.hover_power_w(mo.hover_power_w);
  en.efficiency_given(mo.efficiency.has_value());
  en.efficiency(mo.efficiency.value_or(0));
  en.avionics_w(mo.avionics_w);
  en.air_density(mo.air_density);
  d.energy(en);
  return d;
}

mission::Vehicle vehicle_from_msg(const msg::VehicleData& d) {
  mission::Vehicle v;
  v.safety_radius_m = d.safety_radius_m();
  v.cruise_speed_mps = d.cruise_speed_mps();
  if (d.speed_range_given()) v.speed_range = mission::SpeedRange{d.speed_min_mps(), d.speed_max_mps()};
  v.accel_max_mps2 = d.accel_max_mps2();
  v.climb_max_mps = d.climb_max_mps();
  v.descent_max_mps = d.descent_max_mps();
  v.airspeed_max_mps = d.airspeed_max_mps();
  v.warn_clearance_m = d.warn_clearance_m();
  v.wp_radius_m = d.wp_radius_m();
  v.acceptance_radius_m = d.acceptance_radius_m();
  v.autopilot =
      d.autopilot() == msg::AUTOPILOT_TRAPEZOID ? mission::Autopilot::trapezoid : mission::Autopilot::arducopter;
  v.jerk_max_mps3 = d.jerk_max_mps3();
  v.accel_corner_mps2 = d.accel_corner_mps2();
  v.accel_z_max_mps2 = d.accel_z_max_mps2();
  v.tilt_max_deg = d.tilt_max_deg();
  const auto& en = d.energy();
  auto& e = v.energy;
  e.model = en.model() == msg::ENERGY_PAPER ? mission::EnergyModelKind::paper : mission::EnergyModelKind::momentum;
  e.e_max_j = en.e_max_j();
  e.reserve = en.reserve();
  e.p_hover_w = en.p_hover_w();
  e.alpha = en.alpha();
  e.beta = en.beta();
  e.dt_s = en.dt_s();
  auto& mo = e.momentum;
  mo.mass_kg = en.mass_kg();
  // Past the limit is refused by the mission limits; no narrowing wraps it into range.
  mo.rotors = static_cast<int>(std::min<uint32_t>(en.rotors(), 1u << 30));
  mo.rotor_radius_m = en.rotor_radius_m();
  mo.drag_area_m2 = en.drag_area_m2();
  mo.profile_power_w = en.profile_power_w();
  mo.tip_speed_mps = en.tip_speed_mps();
  mo.induced_factor = en.induced_factor();
  mo.hover_power_w = en.hover_power_w();
  if (en.efficiency_given()) mo.efficiency = en.efficiency();
  mo.avionics_w = en.avionics_w();
  mo.air_density = en.air_density();
  return v;
}

msg::Point3 point_to_msg(const Vec3& p) {
  msg::Point3 q;
  q.x(p.x());
  q.y(p.y());
  q.z(p.z());
  return q;
}
Vec3 point_from_msg(const msg::Point3& p) { return {p.x(), p.y(), p.z()}; }

namespace {
msg::Point3 point(const Vec3& p) { return point_to_msg(p); }
Vec3 point(const msg::Point3& p) { return point_from_msg(p); }
}  // namespace

msg::PlanRequest request_from_mission(const mission::Mission& m, const std::string& request_id,
                                      const std::string& client_id, bool energy_ignored) {
  msg::PlanRequest r;
  r.request_id(request_id);
  r.client_id(client_id);
  r.mission_name(m.name);
  r.start(point(m.start));
  r.goal(point(m.goal));
  r.band_min_m(m.band.min_m);
  r.band_max_m(m.band.max_m);
  r.task_samples_per_segment(static_cast<uint32_t>(m.planner.task_samples_per_segment));
  r.vehicle(vehicle_to_msg(m.vehicle));
  msg::WindData wind;
  wind.speed_mps(m.wind.speed_mps);
  wind.from_deg(m.wind.from_deg);
  r.wind(wind);
  msg::CostWeights w;
  w.range(m.weights.range);
  w.safe(m.weights.safe);
  w.task(m.weights.task);
  w.energy(m.weights.energy);
  r.weights(w);
  r.planner(planner_to_msg(m.planner));
  r.deadline_s(m.planner.deadline_s);
  r.energy_ignored(energy_ignored);
  r.islands(static_cast<uint32_t>(std::max(0, m.planner.islands)));
  return r;
}

msg::PlannerConfig planner_to_msg(const mission::PlannerSettings& s) {
  msg::PlannerConfig p;
  p.preset(s.preset);
  p.algorithm(s.algorithm);
  p.waypoints(static_cast<uint32_t>(s.waypoints));
  p.particles(static_cast<uint32_t>(s.particles));
  p.iterations(static_cast<uint32_t>(s.iterations));
  p.seed(s.seed);
  p.migration_interval(static_cast<uint32_t>(s.migration.interval));
  p.migrants(static_cast<uint32_t>(s.migration.migrants));
  p.migration_timeout_ms(static_cast<uint32_t>(s.migration.timeout_ms));
  for (const auto& [name, value] : s.params) {
    msg::Param param;
    param.name(name);
    param.value(value);
    p.params().push_back(param);
  }
  return p;
}

msg::SeedRoute route_to_msg(const planning::ReferenceRoute& route) {
  msg::SeedRoute r;
  for (const Vec3& p : route.polyline) r.polyline().push_back(point(p));
  return r;
}

planning::ReferenceRoute route_from_msg(const msg::SeedRoute& r) {
  planning::ReferenceRoute route;
  for (const auto& p : r.polyline()) route.polyline.push_back(point(p));
  return route;
}

std::string bounded(const std::string& text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  std::size_t cut = max_bytes >= 3 ? max_bytes - 3 : 0;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 sequence
  return text.substr(0, cut) + std::string("...").substr(0, max_bytes - cut);
}

mission::Mission mission_from_request(const msg::PlanRequest& r, const msg::WorldData& world, int islands) {
  mission::Mission m;
  world_from_msg(world, m);
  m.name = str(r.mission_name());
  m.start = point(r.start());
  m.goal = point(r.goal());
  m.band = {r.band_min_m(), r.band_max_m()};
  m.vehicle = vehicle_from_msg(r.vehicle());
  m.wind = {r.wind().speed_mps(), r.wind().from_deg()};
  m.weights = {r.weights().range(), r.weights().safe(), r.weights().task(), r.weights().energy()};
  const auto& p = r.planner();
  auto& s = m.planner;
  s.preset = str(p.preset());
  s.algorithm = str(p.algorithm());
  s.waypoints = static_cast<int>(p.waypoints());
  s.particles = static_cast<int>(p.particles());
  s.iterations = static_cast<int>(p.iterations());
  s.seed = p.seed();
  s.islands = islands;
  s.migration = {static_cast<int>(p.migration_interval()), static_cast<int>(p.migrants()),
                 static_cast<int>(p.migration_timeout_ms())};
  for (const auto& param : p.params()) s.params[str(param.name())] = param.value();
  s.deadline_s = r.deadline_s();
  s.task_samples_per_segment = static_cast<int>(r.task_samples_per_segment());
  return m;
}

msg::CostBreakdown breakdown_to_msg(const cost::CostBreakdown& b) {
  msg::CostBreakdown m;
  m.length_m(b.length_m);
  m.J_range(b.J_range);
  m.J_safe(b.J_safe);
  m.J_task(b.J_task);
  m.J_area(b.J_area);
  m.energy_J(b.energy_J);
  m.J_energy(b.J_energy);
  m.J_total(b.J_total);
  m.feasible(b.feasible);
  m.collision_free(b.collision_free);
  m.above_terrain(b.above_terrain);
  m.within_band(b.within_band);
  m.inside_area(b.inside_area);
  m.within_limits(b.within_limits);
  m.within_battery(b.within_battery);
  m.flyable(b.flyable);
  m.min_clearance_m(b.min_clearance_m);
  m.flight_time_s(b.flight_time_s);
  m.battery_percent(b.battery_percent);
  m.max_airspeed_mps(b.max_airspeed_mps);
  m.energy_model(b.energy_model == mission::EnergyModelKind::paper ? msg::ENERGY_PAPER : msg::ENERGY_MOMENTUM);
  m.speeds_mps(b.speeds_mps);
  m.leg_time_s(b.leg_time_s);
  m.autopilot(b.autopilot == mission::Autopilot::arducopter ? msg::AUTOPILOT_ARDUCOPTER : msg::AUTOPILOT_TRAPEZOID);
  m.waypoint_times_s(b.waypoint_times_s);
  m.tilt_limited(b.tilt_limited);
  return m;
}

cost::CostBreakdown breakdown_from_msg(const msg::CostBreakdown& m) {
  cost::CostBreakdown b;
  b.length_m = m.length_m();
  b.J_range = m.J_range();
  b.J_safe = m.J_safe();
  b.J_task = m.J_task();
  b.J_area = m.J_area();
  b.energy_J = m.energy_J();
  b.J_energy = m.J_energy();
  b.J_total = m.J_total();
  b.feasible = m.feasible();
  b.collision_free = m.collision_free();
  b.above_terrain = m.above_terrain();
  b.within_band = m.within_band();
  b.inside_area = m.inside_area();
  b.within_limits = m.within_limits();
  b.within_battery = m.within_battery();
  b.flyable = m.flyable();
  b.min_clearance_m = m.min_clearance_m();
  b.flight_time_s = m.flight_time_s();
  b.battery_percent = m.battery_percent();
  b.max_airspeed_mps = m.max_airspeed_mps();
  b.energy_model =
      m.energy_model() == msg::ENERGY_PAPER ? mission::EnergyModelKind::paper : mission::EnergyModelKind::momentum;
  b.speeds_mps = m.speeds_mps();
  b.leg_time_s = m.leg_time_s();
  b.autopilot =
      m.autopilot() == msg::AUTOPILOT_TRAPEZOID ? mission::Autopilot::trapezoid : mission::Autopilot::arducopter;
  b.waypoint_times_s = m.waypoint_times_s();
  b.tilt_limited = m.tilt_limited();
  return b;
}

planning::PlanResult plan_result_from_msg(const msg::PlanResult& r) {
  planning::PlanResult p;
  p.algorithm = str(r.algorithm());
  p.seed = r.seed();
  p.islands = static_cast<int>(r.islands());
  p.best_island = static_cast<int>(r.island());
  for (const auto& q : r.waypoints()) p.path.push_back(point(q));
  p.speeds = r.speeds();
  p.cost = breakdown_from_msg(r.cost());
  p.convergence = r.convergence();
  p.evaluations = r.evaluations();
  p.wall_time_s = r.wall_time_s();
  p.migration_wait_ms_per_epoch = r.migration_wait_ms_per_epoch();
  p.stop = optim::stop_reason_from_string(str(r.stop_reason()));
  p.margin_dropped = r.margin_dropped();
  if (str(r.stop_reason()) == "partial")
    for (const auto island : r.answered_islands()) p.islands_answered.push_back(static_cast<int>(island));
  return p;
}

msg::PlannerFigures figures_to_msg(const planning::PlanResult& r) {
  msg::PlannerFigures f;
  f.algorithm(r.algorithm);
  f.cost(breakdown_to_msg(r.cost));
  f.planning_time_s(r.wall_time_s);
  f.time_to_first_solution_s(r.time_to_first_solution_s);
  for (const Vec3& p : r.path) f.waypoints().push_back(point(p));
  f.speeds(r.speeds);
  return f;
}

planning::PlanResult plan_result_from_figures(const msg::PlannerFigures& f) {
  planning::PlanResult r;
  r.algorithm = str(f.algorithm());
  r.cost = breakdown_from_msg(f.cost());
  r.wall_time_s = f.planning_time_s();
  r.time_to_first_solution_s = f.time_to_first_solution_s();
  for (const auto& q : f.waypoints()) r.path.push_back(point(q));
  r.speeds = f.speeds();
  return r;
}

namespace {
// The field, const or not.
template <class Report>
auto& figures_field(Report& r, std::size_t baseline, bool widened) {
  switch (baseline) {
    case 0:
      return widened ? r.baseline_with_margin() : r.baseline();
    case 1:
      return widened ? r.informed_rrtstar_with_margin() : r.informed_rrtstar();
    case 2:
      return widened ? r.bitstar_with_margin() : r.bitstar();
    default:
      throw std::out_of_range("no comparison report field for baseline " + std::to_string(baseline));
  }
}
}  // namespace

msg::PlannerFigures& baseline_figures(msg::ComparisonReport& r, std::size_t baseline, bool widened) {
  return figures_field(r, baseline, widened);
}

const msg::PlannerFigures& baseline_figures(const msg::ComparisonReport& r, std::size_t baseline, bool widened) {
  return figures_field(r, baseline, widened);
}

void baselines_to_report(const planning::Comparison& c, msg::ComparisonReport& out) {
  for (std::size_t b = 0; b < c.baselines.size() && b < planning::kBaselineAlgorithms.size(); ++b) {
    baseline_figures(out, b, false) = figures_to_msg(c.baselines[b].world);
    if (c.baselines[b].with_margin) baseline_figures(out, b, true) = figures_to_msg(*c.baselines[b].with_margin);
  }
}

const char* to_string(msg::ErrorCode code) {
  switch (code) {
    case msg::NONE:
      return "NONE";
    case msg::INVALID_REQUEST:
      return "INVALID_REQUEST";
    case msg::START_OUTSIDE_MAP:
      return "START_OUTSIDE_MAP";
    case msg::GOAL_OUTSIDE_MAP:
      return "GOAL_OUTSIDE_MAP";
    case msg::START_OCCUPIED:
      return "START_OCCUPIED";
    case msg::GOAL_OCCUPIED:
      return "GOAL_OCCUPIED";
    case msg::INVALID_PLANNER:
      return "INVALID_PLANNER";
    case msg::NO_WORLD:
      return "NO_WORLD";
    case msg::NO_PLANNERS:
      return "NO_PLANNERS";
    case msg::TIMEOUT:
      return "TIMEOUT";
    case msg::NO_VALID_PATH:
      return "NO_VALID_PATH";
    case msg::CANCELED:
      return "CANCELED";
    case msg::BUSY:
      return "BUSY";
  }
  return "UNKNOWN";
}

bool same_world(const msg::WorldData& a, const msg::WorldData& b) { return a == b; }

}  // namespace uavplan::dds
