#include "uavplan/geometry/centre_grid.hpp"

#include <algorithm>
#include <limits>

namespace uavplan::geometry {

CentreGrid::CentreGrid(const std::vector<Vec2>& points, double min_cell) : points_(points) {
  if (points_.empty()) return;
  double x_hi = -std::numeric_limits<double>::infinity(), y_hi = x_hi;
  x0_ = y0_ = std::numeric_limits<double>::infinity();
  for (const Vec2& p : points_) {
    if (!p.allFinite()) continue;  // (no valid world has one: it lands in a corner cell)
    x0_ = std::min(x0_, p.x()), y0_ = std::min(y0_, p.y());
    x_hi = std::max(x_hi, p.x()), y_hi = std::max(y_hi, p.y());
  }
  if (!(x0_ <= x_hi)) x0_ = y0_ = x_hi = y_hi = 0;
  // About one point a cell (by area: a 2.5 km x 40 m strip gets cells of
  // its own density, not 2.5 km / sqrt(n)), never cells smaller than the
  // usual reach, and never more cells than 2 per point along an axis.
  const double n = static_cast<double>(points_.size());
  const double floor_m = std::max(min_cell, 1e-6);
  const double width = std::max(x_hi - x0_, floor_m), depth = std::max(y_hi - y0_, floor_m);
  cell_ = std::max(floor_m, std::sqrt(width * depth / n));
  cols_ = std::min<long>(static_cast<long>((x_hi - x0_) / cell_) + 1, static_cast<long>(2 * n) + 1);
  rows_ = std::min<long>(static_cast<long>((y_hi - y0_) / cell_) + 1, static_cast<long>(2 * n) + 1);
  cell_ = std::max({cell_, (x_hi - x0_) / static_cast<double>(cols_), (y_hi - y0_) / static_cast<double>(rows_)});
  // Counting sort by cell: one allocation for all cells.
  const auto cells = static_cast<std::size_t>(cols_ * rows_);
  std::vector<std::size_t> cell_of(points_.size());
  start_.assign(cells + 1, 0);
  for (std::size_t k = 0; k < points_.size(); ++k) {
    cell_of[k] = static_cast<std::size_t>(row(points_[k].y()) * cols_ + col(points_[k].x()));
    ++start_[cell_of[k] + 1];
  }
  for (std::size_t c = 1; c <= cells; ++c) start_[c] += start_[c - 1];
  items_.resize(points_.size());
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < points_.size(); ++k) items_[fill[cell_of[k]]++] = k;
}

}  // namespace uavplan::geometry
