#include "uavplan/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavplan::geometry {

namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

Vec2 nearest_on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  return (nearest_on_segment(p, a, b) - p).norm();
}

bool on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  return cross(a, b, p) == 0 && p.x() >= std::min(a.x(), b.x()) && p.x() <= std::max(a.x(), b.x()) &&
         p.y() >= std::min(a.y(), b.y()) && p.y() <= std::max(a.y(), b.y());
}

// Closed segments ab and cd share a point.
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return on_segment(a, c, d) || on_segment(b, c, d) || on_segment(c, a, b) || on_segment(d, a, b);
}

}  // namespace

std::pair<Vec2, Vec2> bounding_box(const Polygon& polygon) {
  Vec2 lo = polygon.front(), hi = polygon.front();
  for (const Vec2& v : polygon) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

double twice_signed_area(const Polygon& polygon) {
  double sum = 0;
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2 &p = polygon[i], &q = polygon[(i + 1) % n];
    sum += p.x() * q.y() - q.x() * p.y();
  }
  return sum;
}

std::vector<Vec2> reflex_corners(const Polygon& polygon, double inset) {
  std::vector<Vec2> out;
  const double orientation = twice_signed_area(polygon) > 0 ? 1.0 : -1.0;
  for (std::size_t i = 0, n = polygon.size(); i < n && n >= 3; ++i) {
    const Vec2 &a = polygon[(i + n - 1) % n], &v = polygon[i], &c = polygon[(i + 1) % n];
    const Vec2 in = v - a, on = c - v;
    if (orientation * (in.x() * on.y() - in.y() * on.x()) >= 0) continue;  // convex or straight
    // At a reflex corner the two edges' directions away from it sum to a
    // vector pointing out of the polygon: inward is the other way.
    const Vec2 bisector = -((a - v).normalized() + (c - v).normalized());
    const Vec2 inward = bisector.norm() > 1e-12 ? Vec2(bisector.normalized()) : Vec2(-on.y(), on.x()).normalized();
    out.push_back(v + inset * inward);
  }
  return out;
}

std::optional<std::string> simple_polygon_problem(const Polygon& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return "a polygon needs at least 3 corners";
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (polygon[i] == polygon[j])
        return "corners " + std::to_string(i) + " and " + std::to_string(j) + " are the same point";
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      const Vec2 &a = polygon[i], &b = polygon[(i + 1) % n], &c = polygon[j], &d = polygon[(j + 1) % n];
      if (adjacent) {
        // Neighbours share one vertex; they must not fold back over each other.
        const Vec2& shared = j == i + 1 ? b : a;
        const Vec2& far_i = j == i + 1 ? a : b;
        const Vec2& far_j = j == i + 1 ? d : c;
        if (cross(shared, far_i, far_j) == 0 && (far_i - shared).dot(far_j - shared) > 0)
          return "edges " + std::to_string(i) + " and " + std::to_string(j) + " overlap";
        continue;
      }
      if (segments_meet(a, b, c, d))
        return "edges " + std::to_string(i) + " and " + std::to_string(j) + " cross (the polygon intersects itself)";
    }
  // Corners on one line up to rounding (lat/lon corners never are exactly
  // collinear in ENU): an area below a millionth of the extent squared.
  const auto [lo, hi] = bounding_box(polygon);
  const double extent = (hi - lo).maxCoeff();
  if (!(std::abs(twice_signed_area(polygon)) > 1e-6 * extent * extent)) return "the corners are collinear (no area)";
  return std::nullopt;
}

bool contains(const Polygon& polygon, const Vec2& p) {
  bool inside = false;
  for (std::size_t i = 0, n = polygon.size(), j = n - 1; i < n; j = i++) {
    const Vec2 &a = polygon[i], &b = polygon[j];
    if (on_segment(p, a, b)) return true;
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double distance_outside(const Polygon& polygon, const Vec2& p) {
  if (contains(polygon, p)) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i)
    best = std::min(best, distance_to_segment(p, polygon[i], polygon[(i + 1) % n]));
  return best;
}

Vec2 nearest_on_boundary(const Polygon& polygon, const Vec2& p) {
  Vec2 nearest = polygon.front();
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2 q = nearest_on_segment(p, polygon[i], polygon[(i + 1) % n]);
    if ((q - p).squaredNorm() < (nearest - p).squaredNorm()) nearest = q;
  }
  return nearest;
}

bool segment_inside(const Polygon& polygon, const Vec2& a, const Vec2& b, Vec2* outside) {
  // The segment can leave the polygon only where it meets the boundary:
  // split it at every such parameter and test each piece's midpoint (and
  // the ends). Exact up to rounding of the split points.
  std::vector<double> cuts{0.0, 1.0};
  const Vec2 d = b - a;
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2 &p = polygon[i], &q = polygon[(i + 1) % n];
    const Vec2 e = q - p;
    const double denom = d.x() * e.y() - d.y() * e.x();
    if (denom != 0) {
      const double t = ((p.x() - a.x()) * e.y() - (p.y() - a.y()) * e.x()) / denom;
      const double s = ((p.x() - a.x()) * d.y() - (p.y() - a.y()) * d.x()) / denom;
      if (t > 0 && t < 1 && s >= 0 && s <= 1) cuts.push_back(t);
    }
    // Vertices on the segment (covers collinear edges and touching corners).
    const double len2 = d.squaredNorm();
    if (len2 > 0) {
      const double t = (p - a).dot(d) / len2;
      if (t > 0 && t < 1) cuts.push_back(t);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  const auto check = [&](double t) {
    const Vec2 point = a + t * d;
    if (contains(polygon, point)) return true;
    if (outside) *outside = point;
    return false;
  };
  if (!check(0) || !check(1)) return false;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    if (cuts[i + 1] > cuts[i] && !check(0.5 * (cuts[i] + cuts[i + 1]))) return false;
  return true;
}

std::vector<Vec2> widened_outline(const Polygon& f, double distance, int arc_steps) {
  std::vector<Vec2> ring;
  for (std::size_t i = 0, n = f.size(); i < n; ++i) {
    const Vec2 in = (f[i] - f[(i + n - 1) % n]).normalized(), out = (f[(i + 1) % n] - f[i]).normalized();
    const double from = std::atan2(-in.x(), in.y());
    double to = std::atan2(-out.x(), out.y());
    if (in.x() * out.y() - in.y() * out.x() > 0) {
      if (to < from) to += 2 * M_PI;
    } else {
      to = from;  // reflex: the offset edges meet inside, drawn straight
    }
    for (int k = 0; k <= arc_steps; ++k) {
      const double a = from + (to - from) * k / arc_steps;
      ring.push_back(f[i] + distance * Vec2(std::cos(a), std::sin(a)));
    }
    ring.push_back(f[i] + distance * Vec2(out.y(), -out.x()));
  }
  return ring;
}

}  // namespace uavplan::geometry
