#include "route_polyline.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan::planning::detail {

std::vector<Vec2> corner_polyline(const std::vector<RoutePiece>& pieces, const std::vector<Circle>& circles,
                                  double max_piece_rad) {
  if (pieces.empty()) return {};
  std::vector<Vec2> out{pieces.front().from};
  for (const RoutePiece& piece : pieces) {
    if (piece.circle >= 0) {
      const Circle& c = circles[static_cast<std::size_t>(piece.circle)];
      // Pieces of at most max_piece_rad: at 30 degrees each corner sits at
      // most 1.035 r off the circle's centre, and the polyline is at most
      // 2.4 % longer than the arc.
      const int n = std::max(1, static_cast<int>(std::ceil(std::abs(piece.span) / max_piece_rad)));
      const double step = piece.span / n;
      for (int i = 0; i < n; ++i) {
        const double mid = piece.from_angle + (i + 0.5) * step;
        const double reach = c.r / std::cos(0.5 * std::abs(step));  // where the two tangents meet
        out.push_back(c.c + reach * Vec2(std::cos(mid), std::sin(mid)));
      }
    }
    out.push_back(piece.to);
  }
  // Drop repeated points (a zero-length tangent), then the tangent points:
  // each lies on the straight line from its neighbour to the arc's corner.
  out.erase(std::unique(out.begin(), out.end(), [](const Vec2& a, const Vec2& b) { return (a - b).norm() < 1e-9; }),
            out.end());
  std::vector<Vec2> kept{out.front()};
  for (std::size_t i = 1; i + 1 < out.size(); ++i) {
    const Vec2 a = out[i] - kept.back(), b = out[i + 1] - out[i];
    const double cross = a.x() * b.y() - a.y() * b.x();
    if (std::abs(cross) > 1e-9 * a.norm() * b.norm() || a.dot(b) < 0) kept.push_back(out[i]);
  }
  if (out.size() > 1) kept.push_back(out.back());
  return kept;
}

// Corners of tiny arcs go, and on a large map the detours of the
// nearest-neighbour graph; the route stays clear. Quadratic in the route's
// corners at worst, each check a walk along one segment.
std::vector<Vec2> shortcut(const TangentGraph& graph, const std::vector<Vec2>& route, double shrink) {
  std::vector<Vec2> out{route.front()};
  std::size_t i = 0;
  while (i + 1 < route.size()) {
    std::size_t j = i + 1;
    for (std::size_t k = route.size() - 1; k > i + 1; --k)
      if (graph.clear(route[i], route[k], shrink)) {
        j = k;
        break;
      }
    out.push_back(route[j]);
    i = j;
  }
  return out;
}

}  // namespace uavplan::planning::detail
