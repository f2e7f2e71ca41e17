#include "route_lifting.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan::planning::detail {

namespace {

// Segment a -> b split where the terrain under it bends away from the chord
// by more than a quarter of the band, so that the lifted route follows hills
// and ridges inside the band (issue 15). Pieces stay longer than four
// times WPNAV_RADIUS (2 m at least), so that the autopilot, cutting each
// corner within it, still flies near every split point.
void follow_terrain(const mission::Mission& m, const Vec2& a, const Vec2& b, int depth, std::vector<Vec2>& out) {
  const auto& t = m.world.terrain;
  const double ta = t.height_at(a.x(), a.y()), tb = t.height_at(b.x(), b.y());
  double bend = 0;
  constexpr int kSamples = 16;
  for (int i = 1; i < kSamples; ++i) {
    const double f = static_cast<double>(i) / kSamples;
    const Vec2 p = a + f * (b - a);
    bend = std::max(bend, std::abs(t.height_at(p.x(), p.y()) - (ta + f * (tb - ta))));
  }
  const bool split = bend > 0.25 * (m.band.max_m - m.band.min_m) && depth < 8 &&
                     (b - a).norm() > 4 * std::max(m.vehicle.wp_radius_m, 0.5);
  if (!split) return;
  const Vec2 mid = 0.5 * (a + b);
  follow_terrain(m, a, mid, depth + 1, out);
  out.push_back(mid);
  follow_terrain(m, mid, b, depth + 1, out);
}

}  // namespace

Path lift(const mission::Mission& m, const std::vector<Vec2>& route_2d) {
  std::vector<Vec2> route;
  for (std::size_t i = 0; i < route_2d.size(); ++i) {
    if (i > 0 && !m.world.terrain.is_flat()) follow_terrain(m, route_2d[i - 1], route_2d[i], 0, route);
    route.push_back(route_2d[i]);
  }
  const auto agl = [&](const Vec3& p) { return p.z() - m.world.terrain.height_at(p.x(), p.y()); };
  const double h0 = agl(m.start), h1 = agl(m.goal);
  double total = 0;
  for (std::size_t i = 1; i < route.size(); ++i) total += (route[i] - route[i - 1]).norm();
  Path out;
  out.reserve(route.size());
  double s = 0;
  for (std::size_t i = 0; i < route.size(); ++i) {
    if (i > 0) s += (route[i] - route[i - 1]).norm();
    const double h = total > 0 ? h0 + (h1 - h0) * s / total : h0;
    out.emplace_back(route[i].x(), route[i].y(), m.world.terrain.height_at(route[i].x(), route[i].y()) + h);
  }
  out.front() = m.start;
  out.back() = m.goal;
  return out;
}

}  // namespace uavplan::planning::detail
