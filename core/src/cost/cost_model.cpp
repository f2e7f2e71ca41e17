#include "uavplan/cost/cost_model.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>

#include "uavplan/autopilot/target_timeline.hpp"
#include "uavplan/cost/flight_checks.hpp"
#include "uavplan/cost/takeoff_landing.hpp"

namespace uavplan::cost {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Altitude-band penalty of one monitoring point (Eq. 14).
double band_penalty(double h, double z_min, double z_max) {
  if (h > z_max) return h - z_max;
  if (h >= z_min) return 0;
  if (h > 0) return z_min - h;
  return kInf;
}

using detail::ObstacleBlock;
constexpr std::size_t kLanes = ObstacleBlock::kLanes;

std::vector<ObstacleBlock> obstacle_blocks(const std::vector<double>& cx, const std::vector<double>& cy,
                                           const std::vector<double>& r, const std::vector<double>& clip) {
  std::vector<ObstacleBlock> blocks((cx.size() + kLanes - 1) / kLanes);
  for (auto& b : blocks)
    for (std::size_t l = 0; l < kLanes; ++l) {
      b.x_lo[l] = b.x_hi[l] = b.y_lo[l] = b.y_hi[l] = b.cx[l] = b.cy[l] = b.radius_eff_sq[l] = 0;
      b.clip_z[l] = -kInf;  // a padding lane: below every segment
    }
  for (std::size_t k = 0; k < cx.size(); ++k) {
    ObstacleBlock& b = blocks[k / kLanes];
    const std::size_t l = k % kLanes;
    b.x_lo[l] = cx[k] - r[k];
    b.x_hi[l] = cx[k] + r[k];
    b.y_lo[l] = cy[k] - r[k];
    b.y_hi[l] = cy[k] + r[k];
    b.cx[l] = cx[k];
    b.cy[l] = cy[k];
    b.radius_eff_sq[l] = r[k] * r[k];
    b.clip_z[l] = clip[k];
  }
  return blocks;
}

// GCC vector extensions: four doubles, one AVX register where the clone has
// AVX2, two SSE2 registers otherwise; one source for both.
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));

// By reference: a function returning an AVX vector would change the ABI
// of the default clone.
struct BlockLanes {
  Lanes x_lo, x_hi, y_lo, y_hi, cx, cy, radius_eff_sq, clip_z;
  explicit BlockLanes(const ObstacleBlock& b) {
    std::memcpy(&x_lo, b.x_lo, sizeof x_lo);
    std::memcpy(&x_hi, b.x_hi, sizeof x_hi);
    std::memcpy(&y_lo, b.y_lo, sizeof y_lo);
    std::memcpy(&y_hi, b.y_hi, sizeof y_hi);
    std::memcpy(&cx, b.cx, sizeof cx);
    std::memcpy(&cy, b.cy, sizeof cy);
    std::memcpy(&radius_eff_sq, b.radius_eff_sq, sizeof radius_eff_sq);
    std::memcpy(&clip_z, b.clip_z, sizeof clip_z);
  }
};

// An axis-aligned box in the ground plane.
struct GroundBox {
  double x_lo, x_hi, y_lo, y_hi;
};

// For blocks [first, last), sets bit l of hits[b - first] when obstacle lane l
// of block b is one that segment (ax, ay, z_low) + (dx, dy) can touch: below
// its clip height, its disk overlapping `box` (which holds the part of the
// segment that can touch anything), and its centre within R of the
// segment's line. Branch-free, four lanes at a time; returns whether any was
// set. The exact cost (segment_cost) decides the rest.
__attribute__((target_clones("avx2", "default"))) bool mark_candidates(const ObstacleBlock* blocks, std::size_t first,
                                                                       std::size_t last, double ax, double ay,
                                                                       double dx, double dy, const GroundBox& box,
                                                                       double z_low, std::uint8_t* hits) {
  const double len2 = dx * dx + dy * dy;
  unsigned any = 0;
  for (std::size_t b = first; b < last; ++b) {
    const BlockLanes o(blocks[b]);
    const Lanes cross = dx * (o.cy - ay) - dy * (o.cx - ax);  // |D| times the line distance
    const auto h = (z_low < o.clip_z) & (o.x_hi >= box.x_lo) & (o.x_lo <= box.x_hi) & (o.y_hi >= box.y_lo) &
                   (o.y_lo <= box.y_hi) & (cross * cross < o.radius_eff_sq * len2);
    const auto bits = static_cast<unsigned>((h[0] & 1) | (h[1] & 2) | (h[2] & 4) | (h[3] & 8));
    hits[b - first] = static_cast<std::uint8_t>(bits);
    any |= bits;
  }
  return any != 0;
}

// The ground box of the part of segment a-b below height z_clip, widened by a
// micrometre so that rounding in the clip never drops a disk the exact cost
// would charge.
GroundBox box_below(const Vec3& a, const Vec3& b, double z_clip) {
  constexpr double kSlack = 1e-6;
  double t0 = 0, t1 = 1;
  if (a.z() >= z_clip) t0 = (z_clip - a.z()) / (b.z() - a.z());
  if (b.z() >= z_clip) t1 = (z_clip - a.z()) / (b.z() - a.z());
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double x0 = a.x() + t0 * dx, x1 = a.x() + t1 * dx;
  const double y0 = a.y() + t0 * dy, y1 = a.y() + t1 * dy;
  return {std::min(x0, x1) - kSlack, std::max(x0, x1) + kSlack, std::min(y0, y1) - kSlack, std::max(y0, y1) + kSlack};
}

}  // namespace

CostModel::ObstacleTable CostModel::obstacle_table(const std::vector<world::Cylinder>& cylinders, double r_safe) {
  ObstacleTable t;
  std::vector<std::size_t> order(cylinders.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cylinders[a].center.x() < cylinders[b].center.x(); });
  t.position.resize(cylinders.size());
  for (std::size_t pos = 0; pos < order.size(); ++pos) {
    const world::Cylinder& c = cylinders[order[pos]];
    t.position[order[pos]] = pos;
    const double r = c.radius + r_safe;
    t.cx.push_back(c.center.x());
    t.cy.push_back(c.center.y());
    t.radius_eff.push_back(r);
    t.radius_eff_sq.push_back(r * r);
    t.clip_z.push_back(c.top_z() + r_safe);
    t.severity.push_back(c.severity);
    t.max_clip_z = std::max(t.max_clip_z, c.top_z() + r_safe);
    t.max_radius_eff = std::max(t.max_radius_eff, r);
  }
  t.x_index = geometry::BucketedKeys(t.cx);
  t.blocks = obstacle_blocks(t.cx, t.cy, t.radius_eff, t.clip_z);
  return t;
}

CostModel::CostModel(const mission::Mission& mission) : CostModel(mission, mission.weights.energy) {}

CostModel::CostModel(const mission::Mission& mission, double energy_weight)
    : terrain_(mission.world.terrain),
      area_(mission.world.area),
      band_(mission.band),
      weights_(mission.weights),
      samples_per_segment_(mission.planner.task_samples_per_segment),
      energy_(mission.vehicle, mission.wind),
      clearance_(mission.world, mission.vehicle.safety_radius_m),
      prisms_(mission.world, mission.vehicle.safety_radius_m),
      p_energy_(energy_weight) {
  obstacles_ = obstacle_table(mission.world.obstacles, mission.vehicle.safety_radius_m);
  // The reserve is what is left on landing: the file's TAKEOFF and LAND
  // draw on the battery too (4c's profile, for the vectors, is the path alone).
  if (mission.vehicle.autopilot == mission::Autopilot::arducopter)
    takeoff_landing_j_ = takeoff_landing(mission, energy_).energy_j;
  if (mission.vehicle.autopilot == mission::Autopilot::arducopter && energy_.momentum()) {
    arducopter_ = std::make_shared<const ArduCopterModel>(mission);
    arducopter_objective_ = std::make_shared<const ArduCopterObjective>(mission, energy_.power_table());
    // The search keeps kTrackingAllowanceM more: its flight is the target's, the vehicle lags it.
    objective_obstacles_ = std::make_shared<const ObstacleTable>(
        obstacle_table(mission.world.obstacles, mission.vehicle.safety_radius_m + kTrackingAllowanceM));
    // And inside the altitude band, where the band leaves room for it.
    const double room = std::clamp(0.25 * (band_.max_m - band_.min_m), 0.0, kTrackingAllowanceM);
    objective_band_ = {band_.min_m + room, band_.max_m - room};
  }
}

double CostModel::length_m(const Vec3* p, std::size_t n) const {
  double length = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) length += (p[j + 1] - p[j]).norm();
  return length;
}

double CostModel::segment_obstacle_cost(const Vec3& a, const Vec3& b, std::size_t k) const {
  return segment_cost(obstacles_, a, b, obstacles_.position[k]);
}

double CostModel::segment_cost(const ObstacleTable& table, const Vec3& a, const Vec3& b, std::size_t k) {
  // 1. Keep the part with z < top + r_safe (z is linear along the segment).
  const double clip = table.clip_z[k];
  if (a.z() >= clip && b.z() >= clip) return 0;
  double t0 = 0, t1 = 1;
  if (a.z() >= clip) t0 = (clip - a.z()) / (b.z() - a.z());
  if (b.z() >= clip) t1 = (clip - a.z()) / (b.z() - a.z());
  const double ax = a.x() + t0 * (b.x() - a.x()), ay = a.y() + t0 * (b.y() - a.y());
  const double dx = (t1 - t0) * (b.x() - a.x()), dy = (t1 - t0) * (b.y() - a.y());

  // Cheap reject: the obstacle's disk misses the clipped segment's box.
  const double cx = table.cx[k], cy = table.cy[k], r = table.radius_eff[k];
  if (cx + r < std::min(ax, ax + dx) || cx - r > std::max(ax, ax + dx) || cy + r < std::min(ay, ay + dy) ||
      cy - r > std::max(ay, ay + dy))
    return 0;

  // 2. Distance from C to the projected segment, closest point clamped.
  const double fx = ax - cx, fy = ay - cy;
  const double len2 = dx * dx + dy * dy;
  const double half_b = fx * dx + fy * dy;
  const double proj = len2 > 0 ? std::clamp(-half_b / len2, 0.0, 1.0) : 0.0;
  const double ex = fx + proj * dx, ey = fy + proj * dy;
  const double d2 = ex * ex + ey * ey;
  // 3. (A point has l = 0 and so costs 0 as well.)
  if (d2 >= table.radius_eff_sq[k] || len2 == 0) return 0;
  const double d = std::sqrt(d2);  // not std::hypot: this is the inner loop

  // 4. Length inside the closed disk: roots of |F + s D|^2 = R^2, s in [0, 1].
  const double c = fx * fx + fy * fy - table.radius_eff_sq[k];
  const double root = std::sqrt(std::max(0.0, half_b * half_b - len2 * c));
  const double s_in = std::clamp((-half_b - root) / len2, 0.0, 1.0);
  const double s_out = std::clamp((-half_b + root) / len2, 0.0, 1.0);
  const double l = (s_out - s_in) * std::sqrt(len2);

  // 5. Eq. 12.
  return d <= l ? r * l : r * l / d;
}

double CostModel::safety(const Vec3* p, std::size_t n) const { return safety(obstacles_, p, n); }

double CostModel::safety(const ObstacleTable& o, const Vec3* p, std::size_t n) const {
  // Segment-major: the x index gives the obstacles whose centres lie in the
  // x-range of the segment's part below the highest clip, widened by the
  // largest R; a branch-free pass over their blocks marks the ones it can
  // touch, and only those get the exact cost, in table order.
  thread_local std::vector<std::uint8_t> hits;
  hits.resize(o.blocks.size());
  double sum = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const Vec3 &a = p[j], &b = p[j + 1];
    const double z_low = std::min(a.z(), b.z());
    if (z_low >= o.max_clip_z) continue;  // above every obstacle
    const GroundBox box = box_below(a, b, o.max_clip_z);
    const double x_lo = box.x_lo - o.max_radius_eff, x_hi = box.x_hi + o.max_radius_eff;
    const std::size_t first = o.x_index.lower_bound(x_lo), last = o.x_index.upper_bound(x_hi);
    if (first == last) continue;
    const std::size_t first_block = first / kLanes, last_block = (last + kLanes - 1) / kLanes;
    if (!mark_candidates(o.blocks.data(), first_block, last_block, a.x(), a.y(), b.x() - a.x(), b.y() - a.y(), box,
                         z_low, hits.data()))
      continue;
    for (std::size_t blk = first_block; blk < last_block; ++blk)
      for (unsigned m = hits[blk - first_block]; m != 0; m &= m - 1) {
        const std::size_t k = blk * kLanes + static_cast<std::size_t>(std::countr_zero(m));
        sum += o.severity[k] * segment_cost(o, a, b, k);
      }
  }
  return weights_.safe * (sum + prisms_.sum(p, n));
}

template <class Visit>
void CostModel::for_each_monitoring_point(const Vec3* p, std::size_t n, Visit&& visit) const {
  if (n == 0) return;
  const int samples = samples_per_segment_;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const Vec3 d = p[j + 1] - p[j];
    for (int i = 0; i < samples; ++i) visit(Vec3(p[j] + (static_cast<double>(i) / samples) * d));
  }
  visit(p[n - 1]);
}

double CostModel::task(const Vec3* p, std::size_t n) const { return task(band_, p, n); }

double CostModel::task(const mission::AltitudeBand& band, const Vec3* p, std::size_t n) const {
  const double z_min = band.min_m, z_max = band.max_m;
  double sum = 0;
  for_each_monitoring_point(
      p, n, [&](const Vec3& q) { sum += band_penalty(q.z() - terrain_.height_at(q.x(), q.y()), z_min, z_max); });
  return weights_.task * sum;
}

double CostModel::task_at(const std::vector<Vec3>& points) const {
  double sum = 0;
  for (const Vec3& q : points) sum += band_penalty(q.z() - terrain_.height_at(q.x(), q.y()), band_.min_m, band_.max_m);
  return weights_.task * sum;
}

double CostModel::area_at(const std::vector<Vec3>& points) const {
  if (!area_.is_polygon()) return 0;
  double sum = 0;
  for (const Vec3& q : points) sum += geometry::distance_outside(area_.polygon, q.head<2>());
  return weights_.task * sum;
}

double CostModel::area(const Vec3* p, std::size_t n) const {
  if (!area_.is_polygon()) return 0;  // the box keeps every waypoint inside a rectangle
  double sum = 0;
  for_each_monitoring_point(p, n,
                            [&](const Vec3& q) { sum += geometry::distance_outside(area_.polygon, q.head<2>()); });
  return weights_.task * sum;
}

namespace {
// Segment lengths for mission-sized paths without allocation.
class LengthBuffer {
 public:
  explicit LengthBuffer(std::size_t n) {
    if (n > stack_.size()) heap_.resize(n);
  }
  double* data() { return heap_.empty() ? stack_.data() : heap_.data(); }

 private:
  std::array<double, 128> stack_;
  std::vector<double> heap_;
};
}  // namespace

double CostModel::geometric_terms(const Vec3* p, std::size_t n, double* lengths, double& length) const {
  length = 0;
  const double j_task = task(p, n);
  if (std::isinf(j_task)) return kInf;  // nothing can make it finite again
  for (std::size_t j = 0; j + 1 < n; ++j) length += lengths[j] = (p[j + 1] - p[j]).norm();
  return weights_.range * length + j_task + safety(p, n) + area(p, n);
}

// The objective on the closed-form flight: J_safe on its polyline (corners
// as blended), J_range its length, energy and time from the target; J_task
// and J_area at the path's monitoring points (the blends move the path
// sideways, not through the band).
double CostModel::arducopter_objective(const Vec3* p, std::size_t n) const {
  const double j_task = task(objective_band_, p, n);
  if (std::isinf(j_task)) return kInf;
  thread_local std::vector<double> speeds;
  thread_local std::vector<Vec3> track;
  speeds.resize(n > 1 ? n - 1 : 0);
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const Vec3 d = p[j + 1] - p[j];
    const double length = d.norm();
    speeds[j] = length > 0 ? energy_.objective_speed(d / length) : 0.0;
  }
  const ArduCopterObjective::Flight f = arducopter_objective_->fly(p, n, speeds.data(), track);
  double j =
      weights_.range * f.length_m + j_task + safety(*objective_obstacles_, track.data(), track.size()) + area(p, n);
  if (p_energy_ != 0) j += p_energy_ * f.energy_j / energy_.e_max_j();
  return j;
}

ArduCopterObjective::Flight CostModel::objective_flight(const Path& path, const std::vector<double>& speeds) const {
  thread_local std::vector<Vec3> track;
  const std::vector<double> capped = energy_.fly(path, speeds).speeds_mps;
  return arducopter_objective_->fly(path.data(), path.size(), capped.data(), track);
}

std::vector<double> CostModel::reachable_speeds(const Path& path, std::vector<double> speeds) const {
  if (!arducopter_ || path.size() < 2 || speeds.size() + 1 != path.size()) return speeds;
  // A leg's command lowered to what its flight peaks at (the cm/s above) is
  // kept where the flight costs no more: the command also sets how early a
  // corner may blend, so not every lower command flies the same.
  constexpr double kRoom = 0.05;  // m/s over the peak a command keeps
  const auto fly = [&](const std::vector<double>& v) { return *flown(path, v); };
  FlownPath f = fly(speeds);
  for (std::size_t j = 0; j < speeds.size(); ++j) {
    const double reached = std::ceil((f.segment_peak_mps[j] + kRoom) * 100) / 100;
    if (!(reached < speeds[j])) continue;
    std::vector<double> trial = speeds;
    trial[j] = reached;
    FlownPath g = fly(trial);
    if (g.completed && g.energy_j <= f.energy_j * (1 + 1e-4)) {
      speeds = std::move(trial);
      f = std::move(g);
    }
  }
  return speeds;
}

double CostModel::objective(const Vec3* p, std::size_t n) const {
  if (arducopter_objective_) return arducopter_objective(p, n);
  LengthBuffer lengths(n);
  double length = 0;
  double j = geometric_terms(p, n, lengths.data(), length);
  if (std::isinf(j) || p_energy_ == 0) return j;
  return j + p_energy_ * energy_.objective_energy_j(p, lengths.data(), n, length) / energy_.e_max_j();
}

double CostModel::total(const Vec3* p, std::size_t n, const double* speeds) const {
  if (arducopter_ && n >= 2)  // the flight's J_total: the same flight breakdown() scores
    return flown_breakdown(Path(p, p + n),
                           speeds ? std::vector<double>(speeds, speeds + (n - 1)) : std::vector<double>{}, {})
        .J_total;
  LengthBuffer lengths(n);
  double length = 0;
  double j = geometric_terms(p, n, lengths.data(), length);
  if (std::isinf(j) || p_energy_ == 0) return j;
  double energy = 0;
  if (energy_.paper() && !speeds)
    energy = energy_.paper()->energy_j(p, lengths.data(), n, length);
  else
    energy = energy_.fly(Path(p, p + n), speeds ? std::vector<double>(speeds, speeds + (n - 1)) : std::vector<double>{})
                 .energy_j;
  return j + p_energy_ * energy / energy_.e_max_j();
}

std::optional<FlownPath> CostModel::flown(const Path& path, const std::vector<double>& speeds,
                                          const std::vector<double>& holds_s) const {
  if (!arducopter_) return std::nullopt;
  return arducopter_->fly(path, energy_.fly(path, speeds).speeds_mps, samples_per_segment_, holds_s);
}

void CostModel::settle_verdict(CostBreakdown& b) const {
  b.J_energy = b.energy_J / energy_.e_max_j();
  b.J_total = b.J_range + b.J_safe + b.J_task + b.J_area + p_energy_ * b.J_energy;
  b.battery_percent = 100 * b.energy_J / energy_.e_max_j();
  b.takeoff_landing_J = takeoff_landing_j_;
  b.within_battery = b.energy_J + b.takeoff_landing_J <= (1 - energy_.reserve()) * energy_.e_max_j();
  b.flyable = b.feasible && b.above_terrain && b.within_band && b.inside_area && b.within_limits && b.within_battery;
}

// Every term and check on the flight ArduCopter makes of the file
// (cost-model.md 4f): J_range on the flown length, J_safe and the
// clearance on the flown track, J_task and J_area at S points per segment
// along it, the time and the energy of the flight itself.
CostBreakdown CostModel::flown_breakdown(const Path& path, const std::vector<double>& speeds,
                                         const std::vector<double>& holds_s) const {
  const FlightProfile commanded = energy_.fly(path, speeds);  // the speeds after the caps, as the file holds them
  const FlownPath f = arducopter_->fly(path, commanded.speeds_mps, samples_per_segment_, holds_s);
  const Vec3* p = f.track.data();
  const std::size_t n = f.track.size();
  CostBreakdown b;
  b.length_m = f.length_m;
  b.J_range = weights_.range * b.length_m;
  b.J_safe = safety(p, n);
  b.J_task = task_at(f.monitoring);
  b.J_area = area_at(f.monitoring);
  b.energy_J = f.energy_j;
  b.min_clearance_m = clearance_.min_clearance_m(f.track);
  b.collision_free = b.min_clearance_m > 0;
  b.feasible = b.J_safe == 0 && std::isfinite(b.J_task) && b.collision_free;
  const FlightChecks checks = check_flight(area_, terrain_, band_, f.track);
  b.lowest_agl_m = checks.lowest_agl_m;
  b.highest_agl_m = checks.highest_agl_m;
  b.above_terrain = checks.above_terrain;
  b.within_band = checks.within_band;
  b.inside_area = checks.inside_area;
  b.max_airspeed_mps = f.max_airspeed_mps;
  b.within_limits = f.completed && f.max_airspeed_mps <= energy_.momentum()->airspeed_limit() + 1e-9;
  settle_verdict(b);
  b.flight_time_s = f.duration_s;
  b.energy_model = energy_.kind();
  b.autopilot = mission::Autopilot::arducopter;
  b.speeds_mps = commanded.speeds_mps;
  b.waypoint_times_s = f.waypoint_times_s;
  b.peak_speeds_mps = f.segment_peak_mps;
  b.tilt_limited = f.tilt_limited;
  // Each segment from passing its first waypoint to passing its second;
  // the last one until the vehicle is at rest, so they add up to the flight.
  for (std::size_t j = 0; j + 1 < f.waypoint_times_s.size(); ++j)
    b.leg_time_s.push_back((j + 2 == f.waypoint_times_s.size() ? f.duration_s : f.waypoint_times_s[j + 1]) -
                           f.waypoint_times_s[j]);
  return b;
}

CostBreakdown CostModel::breakdown(const Path& path, const std::vector<double>& speeds,
                                   const std::vector<double>& holds_s) const {
  if (arducopter_ && path.size() >= 2) return flown_breakdown(path, speeds, holds_s);
  const Vec3* p = path.data();
  const std::size_t n = path.size();
  const FlightProfile flight = energy_.fly(path, speeds);
  CostBreakdown b;
  b.length_m = length_m(p, n);
  b.J_range = weights_.range * b.length_m;
  b.J_safe = safety(p, n);
  b.J_task = task(p, n);
  b.J_area = area(p, n);
  b.energy_J = flight.energy_j;
  b.min_clearance_m = clearance_.min_clearance_m(path);
  b.collision_free = b.min_clearance_m > 0;
  b.feasible = b.J_safe == 0 && std::isfinite(b.J_task) && b.collision_free;
  const FlightChecks checks = check_flight(area_, terrain_, band_, path);
  b.lowest_agl_m = checks.lowest_agl_m;
  b.highest_agl_m = checks.highest_agl_m;
  b.above_terrain = checks.above_terrain;
  b.within_band = checks.within_band;
  b.inside_area = checks.inside_area;
  b.within_limits = flight.within_limits;
  settle_verdict(b);
  b.flight_time_s = flight.time_s;
  b.max_airspeed_mps = flight.max_airspeed_mps;
  b.energy_model = energy_.kind();
  b.speeds_mps = flight.speeds_mps;
  b.leg_time_s = flight.leg_time_s;
  return b;
}

}  // namespace uavplan::cost
