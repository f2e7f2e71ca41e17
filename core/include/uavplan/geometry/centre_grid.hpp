#pragma once
// A uniform grid over points of the plane (the centres of trees, of circles):
// which of them can lie within a distance of a point or a segment, and which
// are nearest. The tangent graph (planning) and the exact clearance (world)
// both ask it.
//
// Every query is exact where it matters: each_near visits every point within
// `reach` of the segment (and some farther ones, which the caller's own test
// rejects); nearest returns exactly the k smallest keys. The segment query
// walks the grid row by row, visiting in each row only the cells the
// segment's reach band crosses, so a long diagonal costs its length in
// cells, not its bounding box's area, and no cell twice. (The hand-written
// walk it replaces skipped a step whenever the clamped lower-left cell of
// its block did not change, so a start south-west of every tree never saw
// that tree's cell: issue 29.)
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "uavplan/geometry/vec.hpp"

namespace uavplan::geometry {

/// proj(item) for each of `items`, in order: the points of a grid over them.
template <class Item, class Proj>
std::vector<Vec2> centres_of(const std::vector<Item>& items, Proj&& proj) {
  std::vector<Vec2> out;
  out.reserve(items.size());
  for (const Item& item : items) out.push_back(proj(item));
  return out;
}

class CentreGrid {
 public:
  CentreGrid() = default;
  /// Cells of about one point each, never smaller than `min_cell` (the
  /// reach most queries ask for: they then see a 3 x 3 block), and never
  /// more than 2 per point along either axis.
  CentreGrid(const std::vector<Vec2>& points, double min_cell);

  [[nodiscard]] std::size_t size() const { return points_.size(); }
  [[nodiscard]] const Vec2& point(std::size_t k) const { return points_[k]; }

  /// visit(k) for every point within `reach` of the segment a..b (a point
  /// when a == b), and maybe a few farther; stops, returning false, as soon
  /// as visit returns false. A non-finite query visits every point.
  template <class Visit>
  bool each_near(const Vec2& a, const Vec2& b, double reach, Visit&& visit) const;

  /// visit(k) for every point of the cells at Chebyshev distance `ring`
  /// (in cells) from p's cell: ring 0 is p's cell, ring 1 the 8 around it.
  /// False when the ring lies wholly outside the grid (no farther ring has
  /// points) or visit returned false.
  template <class Visit>
  bool each_in_ring(const Vec2& p, long ring, Visit&& visit) const;

  /// The k points (fewer when there are fewer) with the smallest
  /// |point - p| - radius(k), each radius in [0, max_radius], exactly, by
  /// rings of cells around p. Sorted by that key.
  template <class Radius>
  [[nodiscard]] std::vector<std::size_t> nearest(const Vec2& p, std::size_t k, double max_radius,
                                                 Radius&& radius) const;

 private:
  [[nodiscard]] long col(double x) const { return clamp_index((x - x0_) / cell_, cols_); }
  [[nodiscard]] long row(double y) const { return clamp_index((y - y0_) / cell_, rows_); }
  static long clamp_index(double v, long n) {
    const double i = std::floor(v);
    if (!(i >= 0)) return 0;  // also NaN
    return i >= static_cast<double>(n - 1) ? n - 1 : static_cast<long>(i);
  }
  template <class Visit>
  bool visit_cells(long j, long i0, long i1, Visit& visit) const {
    const auto base = static_cast<std::size_t>(j * cols_);
    for (std::size_t e = start_[base + static_cast<std::size_t>(i0)];
         e < start_[base + static_cast<std::size_t>(i1) + 1]; ++e)
      if (!visit(items_[e])) return false;
    return true;
  }
  // The y interval row j's points lie in, open-ended at the grid's edges
  // (where the index clamps), padded against rounding.
  [[nodiscard]] double row_low(long j) const {
    return j == 0 ? -INFINITY : y0_ + static_cast<double>(j) * cell_ - kPadM;
  }
  [[nodiscard]] double row_high(long j) const {
    return j == rows_ - 1 ? INFINITY : y0_ + static_cast<double>(j + 1) * cell_ + kPadM;
  }

  static constexpr double kPadM = 1e-6;
  std::vector<Vec2> points_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  long cols_ = 0, rows_ = 0;
  // The points of cell (i, j) are items_[start_[j * cols + i] .. start_[j * cols + i + 1]):
  // cells in row-major order, so a run of cells in one row is one slice.
  std::vector<std::size_t> start_;
  std::vector<std::size_t> items_;
};

template <class Visit>
bool CentreGrid::each_near(const Vec2& a, const Vec2& b, double reach, Visit&& visit) const {
  if (points_.empty()) return true;
  if (!a.allFinite() || !b.allFinite() || !(reach >= 0) || !std::isfinite(reach)) {
    for (std::size_t k = 0; k < points_.size(); ++k)
      if (!visit(k)) return false;
    return true;
  }
  const double r = reach + kPadM;
  const Vec2 d = b - a;
  const long j0 = row(std::min(a.y(), b.y()) - r), j1 = row(std::max(a.y(), b.y()) + r);
  for (long j = j0; j <= j1; ++j) {
    // The part of the segment within r of the row's y interval, then its x
    // extent widened by r: every point of the row within r of the segment.
    double t_lo = 0, t_hi = 1;
    const double lo = row_low(j) - r, hi = row_high(j) + r;
    if (d.y() == 0) {
      if (a.y() < lo || a.y() > hi) continue;
    } else {
      const double ta = (lo - a.y()) / d.y(), tb = (hi - a.y()) / d.y();
      t_lo = std::max(0.0, std::min(ta, tb));
      t_hi = std::min(1.0, std::max(ta, tb));
      if (t_lo > t_hi) continue;
    }
    const double xa = a.x() + t_lo * d.x(), xb = a.x() + t_hi * d.x();
    if (!visit_cells(j, col(std::min(xa, xb) - r), col(std::max(xa, xb) + r), visit)) return false;
  }
  return true;
}

template <class Visit>
bool CentreGrid::each_in_ring(const Vec2& p, long ring, Visit&& visit) const {
  if (points_.empty()) return false;
  const long ci = col(p.x()), cj = row(p.y());
  const long i0 = ci - ring, i1 = ci + ring, j0 = cj - ring, j1 = cj + ring;
  if (i0 < 0 && j0 < 0 && i1 > cols_ - 1 && j1 > rows_ - 1) return false;
  for (long j = std::max(0L, j0); j <= std::min(rows_ - 1, j1); ++j) {
    if (j == j0 || j == j1) {  // the ring's bottom and top rows: all of them
      if (!visit_cells(j, std::max(0L, i0), std::min(cols_ - 1, i1), visit)) return false;
      continue;
    }
    if (i0 >= 0 && !visit_cells(j, i0, i0, visit)) return false;  // its sides: two cells a row
    if (i1 <= cols_ - 1 && !visit_cells(j, i1, i1, visit)) return false;
  }
  return true;
}

template <class Radius>
std::vector<std::size_t> CentreGrid::nearest(const Vec2& p, std::size_t k, double max_radius, Radius&& radius) const {
  std::vector<std::pair<double, std::size_t>> found;
  if (points_.empty() || k == 0) return {};
  const long ci = col(p.x()), cj = row(p.y());
  for (long ring = 0;; ++ring) {
    const bool inside = each_in_ring(p, ring, [&](std::size_t m) {
      found.push_back({(points_[m] - p).norm() - radius(m), m});
      return true;
    });
    if (!inside) break;  // every point seen
    if (found.size() < k) continue;
    std::nth_element(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(k - 1), found.end());
    // No point outside the rings searched is nearer than the square's sides
    // that are not the grid's edge (beyond those, no cells).
    double outside = INFINITY;
    if (ci - ring > 0) outside = std::min(outside, p.x() - (x0_ + static_cast<double>(ci - ring) * cell_));
    if (ci + ring < cols_ - 1) outside = std::min(outside, x0_ + static_cast<double>(ci + ring + 1) * cell_ - p.x());
    if (cj - ring > 0) outside = std::min(outside, p.y() - (y0_ + static_cast<double>(cj - ring) * cell_));
    if (cj + ring < rows_ - 1) outside = std::min(outside, y0_ + static_cast<double>(cj + ring + 1) * cell_ - p.y());
    if (found[k - 1].first <= outside - max_radius - kPadM) break;
  }
  const std::size_t keep = std::min(k, found.size());
  std::partial_sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(keep), found.end());
  std::vector<std::size_t> out;
  out.reserve(keep);
  for (std::size_t m = 0; m < keep; ++m) out.push_back(found[m].second);
  return out;
}

}  // namespace uavplan::geometry
