#include "uavplan/world/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace uavplan::world {

double signed_distance(const Cylinder& c, const Vec3& p) {
  // The usual capped-cylinder distance: outside part plus inside part.
  // std::sqrt, not std::hypot: this is the inner loop of the search, and
  // validated coordinates (|x| <= 1e5 m) cannot overflow the squares.
  const double dx = p.x() - c.center.x(), dy = p.y() - c.center.y();
  const double dr = std::sqrt(dx * dx + dy * dy) - c.radius;
  const double dz = std::max(c.base_z - p.z(), p.z() - c.top_z());
  const double ro = std::max(dr, 0.0), zo = std::max(dz, 0.0);
  const double outside = std::sqrt(ro * ro + zo * zo);
  const double inside = std::min(std::max(dr, dz), 0.0);
  return outside + inside;
}

namespace {

// Golden-section search for the minimum of f over [0, 1]. f is convex
// (a convex function of an affine map), so the bracket always holds a
// minimiser; 80 steps shrink it by 0.618^80 ~ 2e-17, below rounding.
template <class F>
std::pair<double, double> minimise_convex(F&& f) {
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0, hi = 1;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 80 && hi - lo > 1e-17; ++i) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInvPhi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInvPhi * (hi - lo);
      f2 = f(x2);
    }
  }
  std::pair<double, double> best{x1, f1};
  if (f2 < best.second) best = {x2, f2};
  // The ends are candidates too (the minimum may sit on one).
  for (double t : {0.0, 1.0})
    if (const double v = f(t); v < best.second) best = {t, v};
  return best;
}

std::pair<double, double> closest_on_segment(const Cylinder& c, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  // The common case in closed form: a segment between the cylinder's base
  // and top planes whose horizontal distance to the axis stays >= radius.
  // There the distance is the horizontal one alone (the vertical part is
  // zero all along), minimised where the 2-D segment comes nearest the axis.
  if (std::min(a.z(), b.z()) >= c.base_z && std::max(a.z(), b.z()) <= c.top_z()) {
    const Vec2 d2 = d.head<2>(), to = c.center - a.head<2>();
    const double len2 = d2.squaredNorm();
    const double t = len2 > 0 ? std::clamp(to.dot(d2) / len2, 0.0, 1.0) : 0.0;
    const double dr = (a.head<2>() + t * d2 - c.center).norm() - c.radius;
    if (dr >= 0) return {t, dr};
  }
  return minimise_convex([&](double t) { return signed_distance(c, a + t * d); });
}

}  // namespace

double segment_signed_distance(const Cylinder& c, const Vec3& a, const Vec3& b) {
  return closest_on_segment(c, a, b).second;
}

namespace {
double max_radius(const std::vector<Cylinder>& cylinders) {
  return std::accumulate(cylinders.begin(), cylinders.end(), 0.0,
                         [](double r, const Cylinder& c) { return std::max(r, c.radius); });
}
}  // namespace

ClearanceChecker::ClearanceChecker(const World& world, double safety_radius_m)
    : cylinders_(world.obstacles),
      prisms_(world.prisms),
      prism_index_(prisms_, safety_radius_m),
      safety_radius_(safety_radius_m),
      max_radius_(max_radius(cylinders_)),
      grid_(geometry::centres_of(cylinders_, [](const Cylinder& c) { return c.center; }),
            2 * (max_radius_ + safety_radius_)) {}

template <class Visit>
void ClearanceChecker::for_each_near(const Vec3& a, const Vec3& b, double reach, Visit&& visit) const {
  grid_.each_near(a.head<2>(), b.head<2>(), reach, visit);
}

bool ClearanceChecker::collision_free(const Path& path) const {
  const double reach = max_radius_ + safety_radius_;
  bool free = true;
  thread_local std::vector<std::size_t> near;
  for (std::size_t j = 0; free && j + 1 < path.size(); ++j) {
    for_each_near(path[j], path[j + 1], reach, [&](std::size_t k) {
      free = segment_signed_distance(cylinders_[k], path[j], path[j + 1]) > safety_radius_;
      return free;
    });
    prism_index_.near(path[j].head<2>(), path[j + 1].head<2>(), 0, near);
    for (std::size_t k : near)
      if (free && !(segment_signed_distance(prisms_[k], path[j], path[j + 1]) > safety_radius_)) free = false;
  }
  return free;
}

std::optional<ClosestApproach> ClearanceChecker::closest_approach(const Path& path) const {
  if ((cylinders_.empty() && prisms_.empty()) || path.empty()) return std::nullopt;
  const Path single{path.front(), path.front()};
  const Path& p = path.size() == 1 ? single : path;
  std::optional<ClosestApproach> best;
  // Any obstacle within `extra` of the path has its centre within
  // max_radius + r_safe + extra of a segment's box: widen until the best
  // found is inside the searched band, so the far obstacles are never scanned
  // one by one unless the path is far from all of them. The test is against
  // the band just searched (the world model's FCL cross-check found the
  // version that tested the next, wider band before searching it).
  for (double extra = 5;; extra *= 10) {
    const bool everything = extra > 1e7;
    for (std::size_t j = 0; j + 1 < p.size(); ++j) {
      const auto consider = [&](std::size_t k) {
        const auto [t, d] = closest_on_segment(cylinders_[k], p[j], p[j + 1]);
        if (!best || d - safety_radius_ < best->clearance_m)
          best = ClosestApproach{j, k, false, p[j] + t * (p[j + 1] - p[j]), d - safety_radius_};
        return true;
      };
      if (everything)
        for (std::size_t k = 0; k < cylinders_.size(); ++k) consider(k);
      else
        for_each_near(p[j], p[j + 1], max_radius_ + safety_radius_ + extra, consider);
      const auto consider_prism = [&](std::size_t k) {
        Vec3 where = p[j];
        const double d = segment_signed_distance(prisms_[k], p[j], p[j + 1], &where);
        if (!best || d - safety_radius_ < best->clearance_m)
          best = ClosestApproach{j, k, true, where, d - safety_radius_};
      };
      thread_local std::vector<std::size_t> near;
      if (everything)
        for (std::size_t k = 0; k < prisms_.size(); ++k) consider_prism(k);
      else
        prism_index_.near(p[j].head<2>(), p[j + 1].head<2>(), extra, near);
      if (!everything)
        for (std::size_t k : near) consider_prism(k);
    }
    if (everything || (best && best->clearance_m <= extra)) break;
  }
  // Only a non-finite path finds nothing: it is not clear of anything.
  if (!best) best = ClosestApproach{0, 0, false, p[0], std::numeric_limits<double>::quiet_NaN()};
  return best;
}

double ClearanceChecker::min_clearance_m(const Path& path) const {
  const auto c = closest_approach(path);
  return c ? c->clearance_m : std::numeric_limits<double>::infinity();
}

}  // namespace uavplan::world
