#include "uavplan/planning/reference_routes.hpp"

#include <algorithm>
#include <cmath>

#include "route_lifting.hpp"
#include "route_polyline.hpp"
#include "tangent_graph.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/limits.hpp"

namespace uavplan::planning {

using detail::TangentGraph;

namespace {

std::vector<ReferenceRoute> routes_on(const mission::Mission& m, const RouteOptions& o, const TangentGraph& graph);

bool past(const std::optional<std::chrono::steady_clock::time_point>& deadline) {
  return deadline && std::chrono::steady_clock::now() >= *deadline;
}

}  // namespace

std::vector<ReferenceRoute> reference_routes(const mission::Mission& m, const RouteOptions& o) {
  const TangentGraph graph(m, o);
  if (graph.exact()) return routes_on(m, o, graph);
  // A large map: each circle joined to the nearest circles it sees finds
  // the way; then, where few enough circles lie near it, the exact graph of
  // those (every circle still blocking) the route inside that corridor.
  // Near-optimal: the optimum may leave the corridor.
  auto rough = routes_on(m, o, graph);
  // No way on the partial graph is no proof: round a clump, the way may
  // join circles that see nearer ones. More partners, up to the full graph.
  for (int partners = 4 * std::max(o.neighbours, 1); rough.empty() && !past(o.deadline); partners *= 4) {
    RouteOptions more = o;
    more.neighbours = partners;
    if (static_cast<std::size_t>(partners) >= graph.circle_count()) more.full_graph_limit = graph.circle_count();
    const TangentGraph wider(m, more);
    rough = routes_on(m, more, wider);
    if (wider.exact()) return rough;
  }
  if (rough.empty()) return rough;
  std::vector<Vec2> corridor;
  for (const Vec3& p : rough.front().polyline) corridor.push_back(p.head<2>());
  for (double width : {30.0, 15.0}) {
    if (past(o.deadline)) break;
    const TangentGraph near(m, o, &corridor, width);
    if (!near.exact()) continue;  // still too many circles: a narrower corridor
    auto refined = routes_on(m, o, near);
    for (auto& r : refined) r.exact = false;
    if (!refined.empty() && refined.front().length_2d_m <= rough.front().length_2d_m) return refined;
  }
  return rough;
}

namespace {

std::vector<ReferenceRoute> routes_on(const mission::Mission& m, const RouteOptions& o, const TangentGraph& graph) {
  std::vector<ReferenceRoute> routes;
  std::vector<double> factor(graph.circle_count(), 1.0);
  for (int r = 0; r < o.count && (r == 0 || !past(o.deadline)); ++r) {
    double length = 0;
    const auto used = graph.shortest(factor, length);
    if (!used) break;
    ReferenceRoute route;
    const auto corners = detail::corner_polyline(graph.pieces(), graph.circles(), M_PI / 6);
    // With a margin, corners go where a straight line keeps half of it, or
    // the search's tracking allowance and a centimetre if that is more.
    const double keep = std::min(o.margin_m, std::max(0.5 * o.margin_m, cost::CostModel::kTrackingAllowanceM + 0.01));
    const double shrink = o.margin_m - keep;
    route.polyline = detail::lift(m, o.margin_m > 0 ? detail::shortcut(graph, corners, shrink) : corners);
    route.length_2d_m = length;  // the edges' own lengths, not the penalised ones
    route.exact = graph.exact();
    route.field_corners = graph.field_corners_on_route();
    const bool repeat = std::any_of(routes.begin(), routes.end(), [&](const ReferenceRoute& other) {
      return other.polyline.size() == route.polyline.size() &&
             std::equal(other.polyline.begin(), other.polyline.end(), route.polyline.begin(),
                        [](const Vec3& a, const Vec3& b) { return (a - b).norm() < 1e-6; });
    });
    if (!repeat) routes.push_back(std::move(route));
    for (int c : *used) factor[static_cast<std::size_t>(c)] *= 3;  // the next route avoids these circles
    if (used->empty()) break;  // the straight line: no other class to find by penalties
  }
  return routes;
}

}  // namespace

std::vector<double> route_to_decision(const ReferenceRoute& route, int waypoints) {
  const Path& p = route.polyline;
  const auto n = static_cast<std::size_t>(waypoints);
  std::vector<Vec3> inner;
  const std::size_t corners = p.size() >= 2 ? p.size() - 2 : 0;
  if (p.size() < 2) {
    // No segment to spread points over (a route from a point to itself):
    // every waypoint where the route is, rather than a division by zero.
    inner.assign(n, p.empty() ? Vec3::Zero() : p.front());
  } else if (corners <= n) {
    // Keep every corner; spread the n - corners extra points over the
    // segments by length (largest remainder).
    std::vector<double> len(p.size() - 1);
    double total = 0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) total += len[i] = (p[i + 1] - p[i]).norm();
    std::vector<std::size_t> extra(len.size(), 0);
    std::size_t left = n - corners;
    for (std::size_t i = 0; i < len.size() && total > 0; ++i) {
      extra[i] = static_cast<std::size_t>(std::floor(static_cast<double>(n - corners) * len[i] / total));
      left -= std::min(left, extra[i]);
    }
    for (std::size_t i = 0; left > 0; i = (i + 1) % len.size(), --left) ++extra[i];
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      if (i > 0) inner.push_back(p[i]);
      for (std::size_t k = 1; k <= extra[i]; ++k)
        inner.push_back(p[i] + (static_cast<double>(k) / static_cast<double>(extra[i] + 1)) * (p[i + 1] - p[i]));
    }
  } else {
    // More corners than waypoints: evenly spaced along the route.
    double total = 0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) total += (p[i + 1] - p[i]).norm();
    std::size_t seg = 0;
    double at = 0;
    for (std::size_t k = 1; k <= n; ++k) {
      const double s = total * static_cast<double>(k) / static_cast<double>(n + 1);
      while (seg + 2 < p.size() && at + (p[seg + 1] - p[seg]).norm() < s) at += (p[seg + 1] - p[seg]).norm(), ++seg;
      const double l = (p[seg + 1] - p[seg]).norm();
      inner.push_back(p[seg] + (l > 0 ? (s - at) / l : 0.0) * (p[seg + 1] - p[seg]));
    }
  }
  std::vector<double> x;
  for (const Vec3& q : inner) x.insert(x.end(), {q.x(), q.y(), q.z()});
  return x;
}

std::optional<std::string> no_route_reason(const mission::Mission& m) {
  RouteOptions o;
  o.count = 1;
  o.margin_m = 0;
  o.flight_agl_m = m.band.max_m;  // trees lower than the band's top can be flown over
  if (!reference_routes(m, o).empty()) return std::nullopt;
  return std::string("no route exists: the obstacles that rise above the altitude band (r + r_safe around each") +
         (m.world.prisms.empty() ? "" : " tree, r_safe around each building") +
         ") and the area's edge separate the start from the goal";
}

std::optional<int> waypoints_for(const std::vector<ReferenceRoute>& routes, int most) {
  if (routes.empty()) return std::nullopt;
  // Two to spare: the energy-aware optimum, the planning margin and the
  // terrain may bend the path where the shortest route does not (a spare
  // waypoint costs nothing: it can lie on a straight segment).
  const auto corners = static_cast<int>(routes.front().polyline.size()) - 2;
  return std::clamp(corners + 2, 3, std::max(3, std::min(most, mission::limits::kMaxWaypoints)));
}

}  // namespace uavplan::planning
