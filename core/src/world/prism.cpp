#include "uavplan/world/prism.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavplan::world {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// The closest points of segments p1 -> q1 and p2 -> q2 (2-D or 3-D): their
// parameters s, t in [0, 1] and the distance (the clamped closest-point
// solution of two segments, as in Ericson, Real-Time Collision Detection 5.1.9).
template <class V>
double closest_segments(const V& p1, const V& q1, const V& p2, const V& q2, double& s, double& t) {
  const V d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  if (a == 0 && e == 0) {
    s = t = 0;
  } else if (a == 0) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e == 0) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + s * d1 - (p2 + t * d2)).norm();
}

// Distance from p to the footprint's boundary.
double boundary_distance(const geometry::Polygon& f, const Vec2& p) {
  double best = kInf;
  for (std::size_t i = 0, n = f.size(); i < n; ++i)
    best = std::min(best, point_segment_distance(p, f[i], f[(i + 1) % n]));
  return best;
}

using Intervals = std::vector<std::pair<double, double>>;

// The pieces [s0, s1] of s in [0, 1] where a + s d lies inside the closed
// footprint, merged. The line can enter or leave only where it meets an
// edge: split there (and at every vertex's projection, which covers edges
// along it and corners touched) and test each piece's midpoint.
void inside_intervals(const geometry::Polygon& f, const Vec2& a, const Vec2& d, Intervals& out) {
  out.clear();
  const double len2 = d.squaredNorm();
  if (len2 == 0) {
    if (geometry::contains(f, a)) out.emplace_back(0.0, 1.0);
    return;
  }
  thread_local std::vector<double> cuts;
  cuts.assign({0.0, 1.0});
  for (std::size_t i = 0, n = f.size(); i < n; ++i) {
    const Vec2 &p = f[i], &q = f[(i + 1) % n];
    const Vec2 e = q - p;
    const double denom = cross2(d, e);
    if (denom != 0) {
      const double t = cross2(p - a, e) / denom, u = cross2(p - a, d) / denom;
      if (t > 0 && t < 1 && u >= 0 && u <= 1) cuts.push_back(t);
    }
    if (const double t = (p - a).dot(d) / len2; t > 0 && t < 1) cuts.push_back(t);
  }
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double lo = cuts[i], hi = cuts[i + 1];
    if (!(hi > lo) || !geometry::contains(f, a + (0.5 * (lo + hi)) * d)) continue;
    if (!out.empty() && out.back().second >= lo)
      out.back().second = hi;
    else
      out.emplace_back(lo, hi);
  }
}

// s with lo <= c0 + s c1 <= hi, intersected into [s_lo, s_hi].
bool slab(double c0, double c1, double lo, double hi, double& s_lo, double& s_hi) {
  if (c1 == 0) return c0 >= lo && c0 <= hi;
  double a = (lo - c0) / c1, b = (hi - c0) / c1;
  if (a > b) std::swap(a, b);
  s_lo = std::max(s_lo, a);
  s_hi = std::min(s_hi, b);
  return s_lo <= s_hi;
}

// s with |a + s d - c| <= r.
bool disk(const Vec2& a, const Vec2& d, const Vec2& c, double r, double& s_lo, double& s_hi) {
  const Vec2 f = a - c;
  const double qa = d.squaredNorm(), qb = f.dot(d), qc = f.squaredNorm() - r * r;
  const double disc = qb * qb - qa * qc;
  if (qa == 0 || disc < 0) return false;
  const double root = std::sqrt(disc);
  s_lo = (-qb - root) / qa;
  s_hi = (-qb + root) / qa;
  return true;
}

// The s of a + s d within r of the edge p -> q: the line meets the capsule
// (convex) in one interval, the union of its meetings with the rectangle
// and the two end disks.
bool capsule(const Vec2& a, const Vec2& d, const Vec2& p, const Vec2& q, double r, double& s_lo, double& s_hi) {
  bool any = false;
  s_lo = kInf, s_hi = -kInf;
  const auto take = [&](double lo, double hi) {
    any = true;
    s_lo = std::min(s_lo, lo);
    s_hi = std::max(s_hi, hi);
  };
  double lo = 0, hi = 0;
  if (disk(a, d, p, r, lo, hi)) take(lo, hi);
  if (disk(a, d, q, r, lo, hi)) take(lo, hi);
  const Vec2 e = q - p;
  const double length = e.norm();
  if (length > 0) {
    const Vec2 u = e / length, n(-u.y(), u.x());
    double r_lo = -kInf, r_hi = kInf;
    if (slab(n.dot(a - p), n.dot(d), -r, r, r_lo, r_hi) && slab(u.dot(a - p), u.dot(d), 0, length, r_lo, r_hi))
      take(r_lo, r_hi);
  }
  return any;
}

// The union of the pieces, clipped to [0, 1], as a length in s.
double union_length(Intervals& pieces) {
  std::sort(pieces.begin(), pieces.end());
  double total = 0, reach = -kInf;
  for (auto [lo, hi] : pieces) {
    lo = std::max(lo, 0.0), hi = std::min(hi, 1.0);
    if (!(hi > lo)) continue;
    if (lo > reach) {
      total += hi - lo;
      reach = hi;
    } else if (hi > reach) {
      total += hi - reach;
      reach = hi;
    }
  }
  return total;
}

// The footprint's box.
struct Bounds {
  double x_lo, x_hi, y_lo, y_hi;
};
Bounds bounds(const geometry::Polygon& f) {
  Bounds b{kInf, -kInf, kInf, -kInf};
  for (const Vec2& v : f) {
    b.x_lo = std::min(b.x_lo, v.x()), b.x_hi = std::max(b.x_hi, v.x());
    b.y_lo = std::min(b.y_lo, v.y()), b.y_hi = std::max(b.y_hi, v.y());
  }
  return b;
}

bool box_misses(const Bounds& f, const Vec2& a, const Vec2& b, double reach) {
  return std::max(a.x(), b.x()) < f.x_lo - reach || std::min(a.x(), b.x()) > f.x_hi + reach ||
         std::max(a.y(), b.y()) < f.y_lo - reach || std::min(a.y(), b.y()) > f.y_hi + reach;
}

}  // namespace

double highest_terrain_under(const Terrain& terrain, const geometry::Polygon& footprint) {
  if (terrain.is_flat() || footprint.empty()) return terrain.height_at(0, 0);
  const ElevationGrid& g = terrain.elevation_grid();
  const Bounds b = bounds(footprint);
  const auto index = [](double v, double origin, double cell, int count, bool up) {
    const double i = (v - origin) / cell;
    const double k = up ? std::ceil(i) : std::floor(i);
    return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(count - 1)));
  };
  const int c0 = index(b.x_lo, g.x0, g.cell_size, g.cols, false), c1 = index(b.x_hi, g.x0, g.cell_size, g.cols, true);
  const int r0 = index(b.y_lo, g.y0, g.cell_size, g.rows, false), r1 = index(b.y_hi, g.y0, g.cell_size, g.rows, true);
  double top = -kInf;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) top = std::max(top, g.at(r, c));
  return top;
}

geometry::Polygon normalized_footprint(geometry::Polygon f) {
  if (f.size() > 1 && f.front() == f.back()) f.pop_back();
  if (geometry::twice_signed_area(f) < 0) std::reverse(f.begin(), f.end());
  return f;
}

double footprint_distance(const geometry::Polygon& f, const Vec2& a, const Vec2& b) {
  if (geometry::contains(f, a) || geometry::contains(f, b)) return 0;
  double best = kInf, s = 0, t = 0;
  for (std::size_t i = 0, n = f.size(); i < n; ++i)
    best = std::min(best, closest_segments(a, b, f[i], f[(i + 1) % n], s, t));
  return best;
}

double segment_signed_distance(const Prism& prism, const Vec3& a, const Vec3& b, Vec3* closest) {
  const geometry::Polygon& f = prism.footprint;
  const double top = prism.top_z();
  const Vec3 d = b - a;
  const auto at = [&](double t) { return Vec3(a + t * d); };
  // The parts below and above the top: z is linear along the segment.
  double below_lo = 0, below_hi = -1, above_lo = 0, above_hi = -1;
  if (a.z() <= top && b.z() <= top) {
    below_lo = 0, below_hi = 1;
  } else if (a.z() >= top && b.z() >= top) {
    above_lo = 0, above_hi = 1;
  } else {
    const double t = std::clamp((top - a.z()) / d.z(), 0.0, 1.0);
    if (a.z() < top)
      below_lo = 0, below_hi = t, above_lo = t, above_hi = 1;
    else
      above_lo = 0, above_hi = t, below_lo = t, below_hi = 1;
  }
  double best = kInf;
  Vec3 where = a;
  const auto take = [&](double distance, double t) {
    if (distance < best) best = distance, where = at(t);
  };
  thread_local Intervals inside;
  if (below_hi >= below_lo) {
    const Vec3 p = at(below_lo), q = at(below_hi);
    const Vec2 pa = p.head<2>(), pd = (q - p).head<2>();
    inside_intervals(f, pa, pd, inside);
    if (!inside.empty()) {
      // It enters the solid: minus the depth of the deepest midpoint.
      double depth = -kInf, t_deepest = below_lo;
      for (const auto& [lo, hi] : inside) {
        const double s = 0.5 * (lo + hi), t = below_lo + s * (below_hi - below_lo);
        const Vec3 m = at(t);
        const double here = std::min(boundary_distance(f, m.head<2>()), top - m.z());
        if (here > depth) depth = here, t_deepest = t;
      }
      if (closest) *closest = at(t_deepest);
      return -std::max(depth, 0.0) - prism.buffer_m;
    }
    double s = 0, u = 0;
    for (std::size_t i = 0, n = f.size(); i < n; ++i)
      take(closest_segments(pa, Vec2(pa + pd), f[i], f[(i + 1) % n], s, u), below_lo + s * (below_hi - below_lo));
  }
  if (above_hi >= above_lo) {
    const Vec3 p = at(above_lo), q = at(above_hi);
    const auto along = [&](double s) { return above_lo + s * (above_hi - above_lo); };
    double s = 0, u = 0;
    for (std::size_t i = 0, n = f.size(); i < n; ++i) {
      const Vec3 e0(f[i].x(), f[i].y(), top), e1(f[(i + 1) % n].x(), f[(i + 1) % n].y(), top);
      take(closest_segments(p, q, e0, e1, s, u), along(s));
    }
    // Over the footprint the top face is nearest: z - top is linear, least
    // at an end of a piece over it.
    inside_intervals(f, p.head<2>(), (q - p).head<2>(), inside);
    for (const auto& [lo, hi] : inside)
      for (const double end : {lo, hi}) take(at(along(end)).z() - top, along(end));
  }
  if (closest) *closest = where;
  return best - prism.buffer_m;
}

double segment_prism_cost(const Prism& prism, const Vec3& a, const Vec3& b, double r_safe) {
  const double reach = r_safe + prism.buffer_m;
  const double clip = prism.top_z() + reach;
  if (a.z() >= clip && b.z() >= clip) return 0;
  double t0 = 0, t1 = 1;
  if (a.z() >= clip) t0 = (clip - a.z()) / (b.z() - a.z());
  if (b.z() >= clip) t1 = (clip - a.z()) / (b.z() - a.z());
  const Vec2 pa = a.head<2>() + t0 * (b - a).head<2>();
  const Vec2 pd = (t1 - t0) * (b - a).head<2>();
  const double length = pd.norm();
  if (length == 0) return 0;  // a point has no length inside (as section 2 step 3)
  const geometry::Polygon& f = prism.footprint;
  if (box_misses(bounds(f), pa, Vec2(pa + pd), reach)) return 0;
  thread_local Intervals pieces, inside;
  pieces.clear();
  inside_intervals(f, pa, pd, inside);
  pieces.insert(pieces.end(), inside.begin(), inside.end());
  double lo = 0, hi = 0;
  for (std::size_t i = 0, n = f.size(); i < n; ++i)
    if (capsule(pa, pd, f[i], f[(i + 1) % n], reach, lo, hi)) pieces.emplace_back(lo, hi);
  const double l = union_length(pieces) * length;
  if (!(l > 0)) return 0;
  double d = 0;
  if (!inside.empty()) {
    double depth = 0;
    for (const auto& [s0, s1] : inside) depth = std::max(depth, boundary_distance(f, pa + (0.5 * (s0 + s1)) * pd));
    d = -depth;
  } else {
    d = footprint_distance(f, pa, pa + pd);
  }
  return l * std::max(0.0, reach - d);
}

PrismIndex::PrismIndex(const std::vector<Prism>& prisms, double reach) {
  if (prisms.empty()) return;
  double x_hi = -kInf, y_hi = -kInf, sizes = 0;
  x0_ = y0_ = kInf;
  for (const Prism& p : prisms) {
    const Bounds b = bounds(p.footprint);
    const double r = reach + p.buffer_m;
    boxes_.push_back({b.x_lo - r, b.x_hi + r, b.y_lo - r, b.y_hi + r});
    const Box& box = boxes_.back();
    x0_ = std::min(x0_, box.x_lo), y0_ = std::min(y0_, box.y_lo);
    x_hi = std::max(x_hi, box.x_hi), y_hi = std::max(y_hi, box.y_hi);
    sizes += std::max(box.x_hi - box.x_lo, box.y_hi - box.y_lo);
  }
  // About one prism a cell and cells about a prism's size: each box is in
  // a few cells, and a query looks at the cells its own box overlaps.
  const double n = static_cast<double>(prisms.size());
  const double extent = std::max({x_hi - x0_, y_hi - y0_, 1e-6});
  cell_ = std::max({extent / std::sqrt(n), sizes / n, 1e-6});
  cols_ = static_cast<long>((x_hi - x0_) / cell_) + 1;
  rows_ = static_cast<long>((y_hi - y0_) / cell_) + 1;
  cells_.resize(static_cast<std::size_t>(cols_ * rows_));
  for (std::size_t k = 0; k < boxes_.size(); ++k) {
    const Box& b = boxes_[k];
    const long i0 = static_cast<long>((b.x_lo - x0_) / cell_),
               i1 = std::min(cols_ - 1, static_cast<long>((b.x_hi - x0_) / cell_));
    const long j0 = static_cast<long>((b.y_lo - y0_) / cell_),
               j1 = std::min(rows_ - 1, static_cast<long>((b.y_hi - y0_) / cell_));
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i) cells_[static_cast<std::size_t>(j * cols_ + i)].push_back(k);
  }
}

void PrismIndex::near(const Vec2& a, const Vec2& b, double extra, std::vector<std::size_t>& out) const {
  out.clear();
  if (boxes_.empty()) return;
  const double x_lo = std::min(a.x(), b.x()) - extra, x_hi = std::max(a.x(), b.x()) + extra;
  const double y_lo = std::min(a.y(), b.y()) - extra, y_hi = std::max(a.y(), b.y()) + extra;
  const double gx_hi = x0_ + static_cast<double>(cols_) * cell_, gy_hi = y0_ + static_cast<double>(rows_) * cell_;
  if (!(x_hi >= x0_ && y_hi >= y0_ && x_lo <= gx_hi && y_lo <= gy_hi)) return;  // also NaN
  const auto cell = [&](double v, double origin, long count) {
    const double i = std::floor((v - origin) / cell_);
    return i < 0 ? 0L : i >= static_cast<double>(count - 1) ? count - 1 : static_cast<long>(i);
  };
  const long i0 = cell(x_lo, x0_, cols_), i1 = cell(x_hi, x0_, cols_);
  const long j0 = cell(y_lo, y0_, rows_), j1 = cell(y_hi, y0_, rows_);
  for (long j = j0; j <= j1; ++j)
    for (long i = i0; i <= i1; ++i)
      for (std::size_t k : cells_[static_cast<std::size_t>(j * cols_ + i)]) {
        const Box& box = boxes_[k];
        if (box.x_hi >= x_lo && box.x_lo <= x_hi && box.y_hi >= y_lo && box.y_lo <= y_hi) out.push_back(k);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace uavplan::world
