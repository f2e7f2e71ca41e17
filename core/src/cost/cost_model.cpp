#include "uavplan/cost/cost_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "uavplan/cost/flight_checks.hpp"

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

}  // namespace

CostModel::CostModel(const mission::Mission& mission) : CostModel(mission, mission.weights.energy) {}

CostModel::CostModel(const mission::Mission& mission, double energy_weight)
    : terrain_(mission.world.terrain),
      area_(mission.world.area),
      band_(mission.band),
      weights_(mission.weights),
      samples_per_segment_(mission.planner.task_samples_per_segment),
      energy_(mission.vehicle.energy, mission.vehicle.cruise_speed_mps),
      clearance_(mission.world, mission.vehicle.safety_radius_m),
      p_energy_(energy_weight),
      cruise_speed_(mission.vehicle.cruise_speed_mps) {
  const double r_safe = mission.vehicle.safety_radius_m;
  const auto& cylinders = mission.world.obstacles;
  std::vector<std::size_t> order(cylinders.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cylinders[a].center.x() < cylinders[b].center.x(); });
  obstacles_.position.resize(cylinders.size());
  for (std::size_t pos = 0; pos < order.size(); ++pos) {
    const world::Cylinder& c = cylinders[order[pos]];
    obstacles_.position[order[pos]] = pos;
    const double r = c.radius + r_safe;
    obstacles_.cx.push_back(c.center.x());
    obstacles_.cy.push_back(c.center.y());
    obstacles_.radius_eff.push_back(r);
    obstacles_.radius_eff_sq.push_back(r * r);
    obstacles_.clip_z.push_back(c.top_z() + r_safe);
    obstacles_.severity.push_back(c.severity);
    obstacles_.max_clip_z = std::max(obstacles_.max_clip_z, c.top_z() + r_safe);
    obstacles_.max_radius_eff = std::max(obstacles_.max_radius_eff, r);
  }
}

double CostModel::length_m(const Vec3* p, std::size_t n) const {
  double length = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) length += (p[j + 1] - p[j]).norm();
  return length;
}

double CostModel::segment_obstacle_cost(const Vec3& a, const Vec3& b, std::size_t k) const {
  return segment_cost(a, b, obstacles_.position[k]);
}

double CostModel::segment_cost(const Vec3& a, const Vec3& b, std::size_t k) const {
  // 1. Keep the part with z < top + r_safe (z is linear along the segment).
  const double clip = obstacles_.clip_z[k];
  if (a.z() >= clip && b.z() >= clip) return 0;
  double t0 = 0, t1 = 1;
  if (a.z() >= clip) t0 = (clip - a.z()) / (b.z() - a.z());
  if (b.z() >= clip) t1 = (clip - a.z()) / (b.z() - a.z());
  const double ax = a.x() + t0 * (b.x() - a.x()), ay = a.y() + t0 * (b.y() - a.y());
  const double dx = (t1 - t0) * (b.x() - a.x()), dy = (t1 - t0) * (b.y() - a.y());

  // Cheap reject: the obstacle's disk misses the clipped segment's box.
  const double cx = obstacles_.cx[k], cy = obstacles_.cy[k], r = obstacles_.radius_eff[k];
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
  if (d2 >= obstacles_.radius_eff_sq[k] || len2 == 0) return 0;
  const double d = std::sqrt(d2);  // not std::hypot: this is the inner loop

  // 4. Length inside the closed disk: roots of |F + s D|^2 = R^2, s in [0, 1].
  const double c = fx * fx + fy * fy - obstacles_.radius_eff_sq[k];
  const double root = std::sqrt(std::max(0.0, half_b * half_b - len2 * c));
  const double s_in = std::clamp((-half_b - root) / len2, 0.0, 1.0);
  const double s_out = std::clamp((-half_b + root) / len2, 0.0, 1.0);
  const double l = (s_out - s_in) * std::sqrt(len2);

  // 5. Eq. 12.
  return d <= l ? r * l : r * l / d;
}

namespace {

// Marks the obstacles in [first, last) that segment (ax, ay, z_low) + (dx, dy)
// can touch: below its clip height, its disk overlapping the segment's box,
// and its centre within R of the segment's line. Branch-free so that it
// vectorises (and, with AVX2 present, runs four obstacles at a time); returns
// whether any was marked.
__attribute__((target_clones("avx2", "default"))) bool mark_candidates(
    const double* cx, const double* cy, const double* r, const double* r2, const double* clip, std::size_t first,
    std::size_t last, double ax, double ay, double dx, double dy, double z_low, unsigned char* hit) {
  const double x_lo = std::min(ax, ax + dx), x_hi = std::max(ax, ax + dx);
  const double y_lo = std::min(ay, ay + dy), y_hi = std::max(ay, ay + dy);
  const double len2 = dx * dx + dy * dy;
  unsigned any = 0;
  for (std::size_t k = first; k < last; ++k) {
    const double cross = dx * (cy[k] - ay) - dy * (cx[k] - ax);  // |D| times the line distance
    const unsigned h = static_cast<unsigned>(z_low < clip[k]) & static_cast<unsigned>(cx[k] + r[k] >= x_lo) &
                       static_cast<unsigned>(cx[k] - r[k] <= x_hi) & static_cast<unsigned>(cy[k] + r[k] >= y_lo) &
                       static_cast<unsigned>(cy[k] - r[k] <= y_hi) &
                       static_cast<unsigned>(cross * cross < r2[k] * len2);
    hit[k - first] = static_cast<unsigned char>(h);
    any |= h;
  }
  return any != 0;
}

}  // namespace

double CostModel::safety(const Vec3* p, std::size_t n) const {
  // Segment-major: a binary search gives the obstacles whose centres lie in
  // the segment's x-range widened by the largest R, a branch-free pass marks
  // the ones it can touch, and only those get the exact cost.
  const auto& o = obstacles_;
  thread_local std::vector<unsigned char> hit;
  hit.resize(o.cx.size());
  double sum = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const Vec3 &a = p[j], &b = p[j + 1];
    const double z_low = std::min(a.z(), b.z());
    if (z_low >= o.max_clip_z) continue;  // above every obstacle
    const double x_lo = std::min(a.x(), b.x()) - o.max_radius_eff, x_hi = std::max(a.x(), b.x()) + o.max_radius_eff;
    const auto first = static_cast<std::size_t>(std::lower_bound(o.cx.begin(), o.cx.end(), x_lo) - o.cx.begin());
    const auto last = static_cast<std::size_t>(
        std::upper_bound(o.cx.begin() + static_cast<std::ptrdiff_t>(first), o.cx.end(), x_hi) - o.cx.begin());
    if (!mark_candidates(o.cx.data(), o.cy.data(), o.radius_eff.data(), o.radius_eff_sq.data(), o.clip_z.data(), first,
                         last, a.x(), a.y(), b.x() - a.x(), b.y() - a.y(), z_low, hit.data()))
      continue;
    for (std::size_t k = first; k < last; ++k)
      if (hit[k - first]) sum += o.severity[k] * segment_cost(a, b, k);
  }
  return weights_.safe * sum;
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

double CostModel::task(const Vec3* p, std::size_t n) const {
  const double z_min = band_.min_m, z_max = band_.max_m;
  double sum = 0;
  for_each_monitoring_point(
      p, n, [&](const Vec3& q) { sum += band_penalty(q.z() - terrain_.height_at(q.x(), q.y()), z_min, z_max); });
  return weights_.task * sum;
}

double CostModel::area(const Vec3* p, std::size_t n) const {
  if (!area_.is_polygon()) return 0;  // the box keeps every waypoint inside a rectangle
  double sum = 0;
  for_each_monitoring_point(p, n,
                            [&](const Vec3& q) { sum += geometry::distance_outside(area_.polygon, q.head<2>()); });
  return weights_.task * sum;
}

double CostModel::total(const Vec3* p, std::size_t n) const {
  const double j_task = task(p, n);
  if (std::isinf(j_task)) return kInf;  // nothing can make it finite again
  // Segment lengths once, for the range and the energy term.
  std::array<double, 128> stack;
  std::vector<double> heap;
  double* lengths = stack.data();
  if (n > stack.size()) {
    heap.resize(n);
    lengths = heap.data();
  }
  double length = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) length += lengths[j] = (p[j + 1] - p[j]).norm();
  double j = weights_.range * length + j_task + safety(p, n) + area(p, n);
  if (p_energy_ != 0) j += p_energy_ * energy_.energy_j(p, lengths, n, length) / energy_.e_max_j();
  return j;
}

CostBreakdown CostModel::breakdown(const Path& path) const {
  const Vec3* p = path.data();
  const std::size_t n = path.size();
  CostBreakdown b;
  b.length_m = length_m(p, n);
  b.J_range = weights_.range * b.length_m;
  b.J_safe = safety(p, n);
  b.J_task = task(p, n);
  b.J_area = area(p, n);
  b.energy_J = energy_.energy_j(p, n);
  b.J_energy = b.energy_J / energy_.e_max_j();
  b.J_total = b.J_range + b.J_safe + b.J_task + b.J_area + p_energy_ * b.J_energy;
  b.min_clearance_m = clearance_.min_clearance_m(path);
  b.collision_free = b.min_clearance_m > 0;
  b.feasible = b.J_safe == 0 && std::isfinite(b.J_task) && b.collision_free;
  const FlightChecks checks = check_flight(area_, terrain_, band_, path);
  b.above_terrain = checks.above_terrain;
  b.within_band = checks.within_band;
  b.inside_area = checks.inside_area;
  b.flyable = b.feasible && b.above_terrain && b.within_band && b.inside_area;
  b.flight_time_s = b.length_m / cruise_speed_;
  b.battery_percent = 100 * b.energy_J / energy_.e_max_j();
  return b;
}

}  // namespace uavplan::cost
