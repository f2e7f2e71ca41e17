#include "tangent_graph.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <tuple>

#include "uavplan/world/prism.hpp"

namespace uavplan::planning::detail {

namespace {

constexpr double kTwoPi = 2 * M_PI;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A building's corner circle is at least this wide (r_safe may be 0), and
// its footprint is cleared to this much less than its reach (rounding of
// the tangent points, which lie on the widened outline itself).
constexpr double kMinPrismReachM = 1e-3;
constexpr double kPrismTolerance = 1e-7;

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double angular_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), kTwoPi);
  return d > M_PI ? kTwoPi - d : d;
}

// Whether the arcs (centre angle, half width) cover the whole circle, to
// within `gap` radians.
bool covers_circle(std::vector<std::pair<double, double>>& arcs, double gap = 1e-9) {
  std::vector<std::pair<double, double>> spans;  // [from, to] in [0, 2 pi), split at 0
  for (const auto& [centre, half] : arcs) {
    if (half >= M_PI) return true;
    double from = std::fmod(centre - half, kTwoPi);
    if (from < 0) from += kTwoPi;
    const double to = from + 2 * half;
    spans.push_back({from, std::min(to, kTwoPi)});
    if (to > kTwoPi) spans.push_back({0, to - kTwoPi});
  }
  std::sort(spans.begin(), spans.end());
  double reached = 0;
  for (const auto& [from, to] : spans) {
    if (from > reached + gap) return false;
    reached = std::max(reached, to);
  }
  return reached >= kTwoPi - gap;
}

std::vector<Vec2> centres(const std::vector<Circle>& circles) {
  return geometry::centres_of(circles, [](const Circle& c) { return c.c; });
}

double max_radius(const std::vector<Circle>& circles) {
  return std::accumulate(circles.begin(), circles.end(), 0.0,
                         [](double r, const Circle& c) { return std::max(r, c.r); });
}

// The half width of the arc of circle k that circle j covers (they overlap).
double covered_half_angle(const Circle& k, const Circle& j, double d) {
  return std::acos(std::clamp((k.r * k.r + d * d - j.r * j.r) / (2 * k.r * d), -1.0, 1.0));
}

}  // namespace

std::vector<Circle> blocking_circles(const mission::Mission& m, const RouteOptions& o) {
  const double r_safe = m.vehicle.safety_radius_m;
  const auto agl = [&](const Vec3& p) { return p.z() - m.world.terrain.height_at(p.x(), p.y()); };
  const double route_agl = o.flight_agl_m.value_or(std::max(agl(m.start), agl(m.goal)));
  std::vector<Circle> circles;
  for (const auto& c : m.world.obstacles)
    if (c.height + r_safe > route_agl) circles.push_back({c.center, c.radius + r_safe + o.margin_m});
  return circles;
}

// A way that enters a dropped circle must cross its rim inside another
// circle, so the routes are the same, and the graph is built on the outline
// of each clump alone: a clump of 2,000 trees is its rim, 10,000 copies of
// a tree one tree (issue 18).
std::vector<Circle> visible_circles(std::vector<Circle> circles) {
  std::sort(circles.begin(), circles.end(), [](const Circle& a, const Circle& b) {
    return std::tie(a.c.x(), a.c.y(), a.r) < std::tie(b.c.x(), b.c.y(), b.r);
  });
  circles.erase(std::unique(circles.begin(), circles.end(),
                            [](const Circle& a, const Circle& b) { return a.c == b.c && a.r == b.r; }),
                circles.end());
  const double max_r = max_radius(circles);
  const geometry::CentreGrid grid(centres(circles), 2 * max_r);
  std::vector<Circle> kept;
  std::vector<std::pair<double, double>> arcs;
  for (std::size_t k = 0; k < circles.size(); ++k) {
    const Circle& ck = circles[k];
    arcs.clear();
    const bool rim_free = grid.each_near(ck.c, ck.c, ck.r + max_r, [&](std::size_t j) {
      if (j == k) return true;
      const Circle& cj = circles[j];
      const double d = (cj.c - ck.c).norm();
      if (d >= ck.r + cj.r || d + cj.r <= ck.r) return true;  // apart, or j inside k
      if (d + ck.r <= cj.r) return false;                     // k inside j
      arcs.push_back({std::atan2(cj.c.y() - ck.c.y(), cj.c.x() - ck.c.x()), covered_half_angle(ck, cj, d)});
      return true;
    });
    if (rim_free && !covers_circle(arcs)) kept.push_back(ck);
  }
  return kept;
}

TangentGraph::TangentGraph(const mission::Mission& m, const RouteOptions& o, const std::vector<Vec2>* corridor,
                           double corridor_m)
    : area_(m.world.area.outline()),
      circles_(visible_circles(blocking_circles(m, o))),
      start_(m.start.head<2>()),
      goal_(m.goal.head<2>()) {
  add_prisms(m, o);
  max_r_ = max_radius(circles_);
  grid_ = geometry::CentreGrid(centres(circles_), 2 * max_r_);
  active_.assign(circles_.size(), corridor == nullptr);
  if (corridor)
    for (std::size_t i = 0; i + 1 < corridor->size(); ++i)
      grid_.each_near((*corridor)[i], (*corridor)[i + 1], corridor_m + max_r_, [&](std::size_t k) {
        if (!active_[k] &&
            segment_distance(circles_[k].c, (*corridor)[i], (*corridor)[i + 1]) < corridor_m + circles_[k].r)
          active_[k] = true;
        return true;
      });
  exact_ = static_cast<std::size_t>(std::count(active_.begin(), active_.end(), true)) <= o.full_graph_limit;
  build(o);
}

std::optional<std::vector<int>> TangentGraph::shortest(const std::vector<double>& circle_factor, double& length) const {
  std::vector<double> dist(pos_.size(), kInf);
  std::vector<std::pair<int, int>> in_edge(pos_.size(), {-1, -1});
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  const auto h = [&](int v) { return (pos_[static_cast<std::size_t>(v)] - goal_).norm(); };
  dist[0] = 0;
  heap.push({h(0), 0});
  while (!heap.empty()) {
    const auto [f, u] = heap.top();
    heap.pop();
    const double d = dist[static_cast<std::size_t>(u)];
    if (f > d + h(u) + 1e-9) continue;  // a stale entry
    if (u == 1) break;
    for (std::size_t e = offsets_[static_cast<std::size_t>(u)]; e < offsets_[static_cast<std::size_t>(u) + 1]; ++e) {
      const Edge& edge = edges_[e];
      const double w = edge.w * (edge.circle >= 0 ? circle_factor[static_cast<std::size_t>(edge.circle)] : 1.0);
      if (d + w < dist[static_cast<std::size_t>(edge.to)]) {
        dist[static_cast<std::size_t>(edge.to)] = d + w;
        in_edge[static_cast<std::size_t>(edge.to)] = {u, static_cast<int>(e)};
        heap.push({d + w + h(edge.to), edge.to});
      }
    }
  }
  if (!std::isfinite(dist[1])) return std::nullopt;
  route_.clear();
  for (int v = 1; v != 0;) {
    const auto [u, e] = in_edge[static_cast<std::size_t>(v)];
    route_.push_back({u, e});
    v = u;
  }
  std::reverse(route_.begin(), route_.end());
  length = 0;
  for (const auto& [u, e] : route_) length += edges_[static_cast<std::size_t>(e)].w;
  std::vector<int> circles_used;
  for (const auto& [u, e] : route_)
    if (const int c = edges_[static_cast<std::size_t>(e)].circle; c >= 0) circles_used.push_back(c);
  return circles_used;
}

std::vector<RoutePiece> TangentGraph::pieces() const {
  std::vector<RoutePiece> out;
  out.reserve(route_.size());
  for (const auto& [u, e] : route_) {
    const Edge& edge = edges_[static_cast<std::size_t>(e)];
    out.push_back({pos_[static_cast<std::size_t>(u)], pos_[static_cast<std::size_t>(edge.to)], edge.circle, edge.from,
                   edge.span});
  }
  return out;
}

int TangentGraph::field_corners_on_route() const {
  return static_cast<int>(std::count_if(route_.begin(), route_.end(), [&](const std::pair<int, int>& step) {
    const int to = edges_[static_cast<std::size_t>(step.second)].to;
    return std::find(field_corners_.begin(), field_corners_.end(), to) != field_corners_.end();
  }));
}

bool TangentGraph::clear(const Vec2& a, const Vec2& b, int skip1, int skip2, double shrink) const {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const bool free = grid_.each_near(a, b, max_r_, [&](std::size_t k) {
    if (static_cast<int>(k) == skip1 || static_cast<int>(k) == skip2) return true;
    const Circle& c = circles_[k];
    const double t = len2 > 0 ? std::clamp((c.c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    if (vertex_of_[k] >= 0) return true;  // a building's corner: its footprint decides (below)
    const double reach = std::max(0.0, c.r - shrink - 1e-9);
    return (a + t * ab - c.c).squaredNorm() >= reach * reach;
  });
  return free && clear_of_prisms(a, b, shrink) && geometry::segment_inside(area_, a, b);
}

// Every blocking building's footprint at least its reach (r_safe +
// margin) from the segment, less `shrink`; exact (world::footprint_distance).
bool TangentGraph::clear_of_prisms(const Vec2& a, const Vec2& b, double shrink) const {
  for (const auto& p : prisms_) {
    const double need = p.reach - shrink - kPrismTolerance;
    if (std::max(a.x(), b.x()) < p.lo.x() - need || std::min(a.x(), b.x()) > p.hi.x() + need ||
        std::max(a.y(), b.y()) < p.lo.y() - need || std::min(a.y(), b.y()) > p.hi.y() + need)
      continue;
    if (world::footprint_distance(p.footprint, a, b) < need) return false;
  }
  return true;
}

// A building is a polygon obstacle: its footprint widened by its reach R
// (r_safe + margin) is the union of the footprint, a band of width R along
// each edge and a disk of radius R at each corner. A shortest way round it
// bends only on the disks of its convex corners, within each corner's
// normal cone (elsewhere the disk lies inside the widened footprint): so
// each convex corner is a circle of the graph with the rest of its rim
// blocked, and every edge and node is checked against the footprints
// exactly. Reflex corners get no circle. The graph stays exact (the
// widened footprint's outline is made of those arcs and of the bitangents
// of neighbouring corners, which are the offset edges).
void TangentGraph::add_prisms(const mission::Mission& m, const RouteOptions& o) {
  const double r_safe = m.vehicle.safety_radius_m;
  const auto agl = [&](const Vec3& p) { return p.z() - m.world.terrain.height_at(p.x(), p.y()); };
  const double route_agl = o.flight_agl_m.value_or(std::max(agl(m.start), agl(m.goal)));
  vertex_of_.assign(circles_.size(), -1);
  cone_.assign(circles_.size(), {0.0, 0.0});  // a tree's rim: nothing blocked of its own
  for (const auto& b : m.world.prisms) {
    double ground = INFINITY;
    for (const Vec2& v : b.footprint) ground = std::min(ground, m.world.terrain.height_at(v.x(), v.y()));
    const double reach = std::max(r_safe + b.buffer_m + o.margin_m, kMinPrismReachM);
    if (!(b.top_z() + reach - ground > route_agl)) continue;  // flown over
    const auto [lo, hi] = geometry::bounding_box(b.footprint);
    prisms_.push_back({b.footprint, reach, lo, hi});
    const auto& f = b.footprint;  // counter-clockwise
    for (std::size_t i = 0, n = f.size(); i < n; ++i) {
      const Vec2 &prev = f[(i + n - 1) % n], &v = f[i], &next = f[(i + 1) % n];
      const Vec2 in = (v - prev).normalized(), out = (next - v).normalized();
      if (in.x() * out.y() - in.y() * out.x() <= 0) continue;  // reflex or straight: no bend here
      // The normal cone: from the outward normal of the edge in to that of
      // the edge out (counter-clockwise); its complement is blocked.
      const double from = std::atan2(-in.x(), in.y()), to = std::atan2(-out.x(), out.y());
      double width = to - from;
      if (width < 0) width += kTwoPi;
      circles_.push_back({v, reach});
      vertex_of_.push_back(static_cast<int>(prisms_.size()) - 1);
      cone_.push_back({from + 0.5 * width + M_PI, M_PI - 0.5 * width - 1e-9});
    }
  }
}

// A point of circle k at angle t: free of the other circles (its blocked
// intervals) and inside the area.
bool TangentGraph::on_circle_free(int k, double t) const {
  for (const auto& [centre, half] : blocked_[static_cast<std::size_t>(k)])
    if (angular_distance(t, centre) < half) return false;
  if (near_prism_[static_cast<std::size_t>(k)] && !point_clear_of_prisms(on(k, t))) return false;
  return !near_edge_[static_cast<std::size_t>(k)] || geometry::contains(area_, on(k, t));
}

// For each circle, the arcs the others cover (centre angle, half width),
// and whether it reaches the area's edge: what every point and arc on it
// is then checked against, without a search.
void TangentGraph::find_overlaps() {
  blocked_.assign(circles_.size(), {});
  near_edge_.assign(circles_.size(), false);
  near_prism_.assign(circles_.size(), false);
  for (std::size_t k = 0; k < circles_.size(); ++k) {
    const Circle& ck = circles_[k];
    grid_.each_near(ck.c, ck.c, ck.r + max_r_, [&](std::size_t j) {
      if (j == k) return true;
      const Circle& cj = circles_[j];
      const double d = (cj.c - ck.c).norm();
      if (d >= ck.r + cj.r) return true;
      // k lies inside j: all of it is blocked. Of two identical circles
      // (a tree given twice) the first keeps its rim, or neither would.
      const bool identical = d < 1e-9 && std::abs(ck.r - cj.r) < 1e-9;
      if (identical && k < j) return true;
      if (d + ck.r <= cj.r) {
        blocked_[k].push_back({0, 4 * M_PI});
        return true;
      }
      if (d + cj.r <= ck.r) return true;  // j inside k: touches no point of k's rim
      blocked_[k].push_back({std::atan2(cj.c.y() - ck.c.y(), cj.c.x() - ck.c.x()), covered_half_angle(ck, cj, d)});
      return true;
    });
    for (std::size_t e = 0; e < area_.size() && !near_edge_[k]; ++e)
      near_edge_[k] = segment_distance(ck.c, area_[e], area_[(e + 1) % area_.size()]) <= ck.r;
    if (!near_edge_[k] && !geometry::contains(area_, ck.c)) near_edge_[k] = true;  // outside: check each point
    if (cone_[k].second > 0) blocked_[k].push_back(cone_[k]);  // a building's corner: only its cone is free
    for (const auto& p : prisms_)
      if (!near_prism_[k] && world::footprint_distance(p.footprint, ck.c, ck.c) < ck.r + p.reach) near_prism_[k] = true;
  }
}

// The arc of circle k from ta over span (ccw) misses every blocked interval.
bool TangentGraph::arc_free(int k, double ta, double span) const {
  for (const auto& [centre, half] : blocked_[static_cast<std::size_t>(k)]) {
    // Distance from the interval's centre to the arc, along the circle.
    double rel = std::fmod(centre - ta, kTwoPi);
    if (rel < 0) rel += kTwoPi;
    const double gap = rel <= span ? 0.0 : std::min(rel - span, kTwoPi - rel);
    if (gap < half) return false;
  }
  const auto kk = static_cast<std::size_t>(k);
  if (!near_edge_[kk] && !near_prism_[kk]) return true;
  const int samples = std::max(2, static_cast<int>(std::ceil(span / 0.05)));
  for (int s = 1; s < samples; ++s) {
    const Vec2 q = on(k, ta + span * s / samples);
    if ((near_edge_[kk] && !geometry::contains(area_, q)) || (near_prism_[kk] && !point_clear_of_prisms(q)))
      return false;
  }
  return true;
}

Vec2 TangentGraph::on(int k, double t) const {
  const Circle& c = circles_[static_cast<std::size_t>(k)];
  return c.c + c.r * Vec2(std::cos(t), std::sin(t));
}

int TangentGraph::node(int k, double t) {
  pos_.push_back(on(k, t));
  const int id = static_cast<int>(pos_.size()) - 1;
  angles_[static_cast<std::size_t>(k)].push_back({std::fmod(std::fmod(t, kTwoPi) + kTwoPi, kTwoPi), id});
  return id;
}

void TangentGraph::edge(int a, int b, double w, int circle, double from, double span) {
  raw_.push_back({a, {b, w, circle, from, span}});
  raw_.push_back({b, {a, w, circle, from + span, -span}});
}

// Calls join(k) for the active circles (but `self`) a node at p is joined
// to: every one in the full graph. Else, in each of kCones directions
// round p, the nearest that p sees (join made a free tangent to it), found
// ring by ring of grid cells, until `wanted` of them (spread over the
// cones) were joined: a visibility Yao graph, whose routes are near the
// shortest. The nearest circles alone would not do: in a dense forest they
// are mostly p's own clump, and all on one side. At most kMaxCandidates
// are tried.
namespace {
// Which eighth of the turn round the origin d points to, without atan2:
// the "diamond angle" dy / (|dx| + |dy|) meets the octants' edges exactly.
std::size_t octant(const Vec2& d) {
  const double sum = std::abs(d.x()) + std::abs(d.y());
  if (!(sum > 0)) return 0;
  const double p = d.y() / sum;                                   // in [-1, 1]
  const double turn = d.x() >= 0 ? (p >= 0 ? p : 4 + p) : 2 - p;  // in [0, 4)
  return std::min<std::size_t>(7, static_cast<std::size_t>(2 * turn));
}
}  // namespace

template <class Join>
void TangentGraph::each_partner(const Vec2& p, int self, std::size_t wanted, Join&& join) const {
  if (exact_) {
    for (std::size_t k = 0; k < circles_.size(); ++k)
      if (active_[k] && static_cast<int>(k) != self) join(static_cast<int>(k));
    return;
  }
  const std::size_t per_cone = (wanted + kCones - 1) / kCones;
  std::array<std::size_t, kCones> joined{};
  std::size_t open = kCones, tried = 0;
  for (long ring = 0; open > 0 && tried < kMaxCandidates; ++ring)
    if (!grid_.each_in_ring(p, ring, [&](std::size_t k) {
          if (!active_[k] || static_cast<int>(k) == self) return true;
          const std::size_t cone = octant(circles_[k].c - p);
          if (joined[cone] >= per_cone) return true;
          ++tried;
          if (join(static_cast<int>(k)) && ++joined[cone] == per_cone) --open;
          return true;
        }))
      break;
}

// Tangents from the point node `id` (start, goal, a reflex corner) to the
// circles it sees.
void TangentGraph::join_point(int id, std::size_t neighbours) {
  const Vec2 p = pos_[static_cast<std::size_t>(id)];
  each_partner(p, -1, neighbours, [&](int k) {
    const Circle& c = circles_[static_cast<std::size_t>(k)];
    const double d = (p - c.c).norm();
    if (d <= c.r) return false;
    const double base = std::atan2(p.y() - c.c.y(), p.x() - c.c.x()), a = std::acos(c.r / d);
    bool made = false;
    for (double t : {base + a, base - a}) {
      const Vec2 q = on(k, t);
      if (on_circle_free(k, t) && clear(p, q, k, -1)) {
        edge(id, node(k, t), (q - p).norm());
        made = true;
      }
    }
    return made;
  });
}

// The outer (same side) and inner (crossing) bitangents of circle i and
// its partners, where free; each pair once.
void TangentGraph::join_circles(int i, std::size_t neighbours) {
  each_partner(circles_[static_cast<std::size_t>(i)].c, i, neighbours, [&](int j) {
    const auto pair = static_cast<std::uint64_t>(std::min(i, j)) << 32 | static_cast<std::uint64_t>(std::max(i, j));
    if (exact_ && j < i) return false;  // each pair once in the full graph
    if (!exact_)
      if (const auto seen = joined_.find(pair); seen != joined_.end()) return seen->second;
    const Circle &ci = circles_[static_cast<std::size_t>(i)], &cj = circles_[static_cast<std::size_t>(j)];
    const double d = (cj.c - ci.c).norm();
    if (d < 1e-12) return false;
    const double base = std::atan2(cj.c.y() - ci.c.y(), cj.c.x() - ci.c.x());
    bool made = false;
    for (int sign : {1, -1}) {
      const double rr = (ci.r - sign * cj.r) / d;
      if (std::abs(rr) > 1) continue;
      const double a = std::acos(rr);
      for (double s : {a, -a}) {
        const double t1 = base + s, t2 = sign == 1 ? t1 : t1 + M_PI;
        const Vec2 p = on(i, t1), q = on(j, t2);
        if (on_circle_free(i, t1) && on_circle_free(j, t2) && clear(p, q, i, j)) {
          edge(node(i, t1), node(j, t2), (q - p).norm());
          made = true;
        }
      }
    }
    if (!exact_) joined_.emplace(pair, made);
    return made;
  });
}

// A concave field's reflex corners, 1 cm inside: a shortest way round the
// field's own edge bends there (issue 15), so each is a node joined to
// start, goal, the other corners and the circles' tangent points.
void TangentGraph::add_field_corners(std::size_t neighbours) {
  std::vector<int> corners;
  for (const Vec2& q : geometry::reflex_corners(area_, kReflexCornerInsetM)) {
    if (!geometry::contains(area_, q) || !point_clear_of_prisms(q) ||
        !grid_.each_near(q, q, max_r_, [&](std::size_t k) { return (q - circles_[k].c).norm() >= circles_[k].r; }))
      continue;  // inside a tree's or a building's margin: no way passes here
    pos_.push_back(q);
    const int id = static_cast<int>(pos_.size()) - 1;
    for (int other : {0, 1})
      if (clear(pos_[static_cast<std::size_t>(other)], q, -1, -1))
        edge(other, id, (q - pos_[static_cast<std::size_t>(other)]).norm());
    for (int c : corners)
      if (clear(pos_[static_cast<std::size_t>(c)], q, -1, -1))
        edge(c, id, (q - pos_[static_cast<std::size_t>(c)]).norm());
    corners.push_back(id);
    field_corners_.push_back(id);
    join_point(id, neighbours);
  }
}

// Arcs between neighbouring tangent points on each circle.
void TangentGraph::add_arcs() {
  for (std::size_t k = 0; k < circles_.size(); ++k) {
    auto& list = angles_[k];
    std::sort(list.begin(), list.end());
    for (std::size_t m = 0; m < list.size(); ++m) {
      const auto [ta, a] = list[m];
      const auto [tb, b] = list[(m + 1) % list.size()];
      if (a == b) continue;
      double span = tb - ta;
      if (span <= 0) span += kTwoPi;
      if (arc_free(static_cast<int>(k), ta, span)) edge(a, b, circles_[k].r * span, static_cast<int>(k), ta, span);
    }
  }
}

void TangentGraph::build(const RouteOptions& o) {
  find_overlaps();
  angles_.resize(circles_.size());
  pos_ = {start_, goal_};
  if (clear(start_, goal_, -1, -1)) edge(0, 1, (goal_ - start_).norm());
  const auto n_near = static_cast<std::size_t>(std::max(o.neighbours, 1));
  for (int end = 0; end < 2; ++end) join_point(end, 4 * n_near);
  add_field_corners(4 * n_near);
  for (int i = 0; i < static_cast<int>(circles_.size()); ++i)
    if (active_[static_cast<std::size_t>(i)]) join_circles(i, n_near);
  add_arcs();
  offsets_.assign(pos_.size() + 1, 0);
  for (const auto& [u, e] : raw_) ++offsets_[static_cast<std::size_t>(u) + 1];
  for (std::size_t i = 1; i < offsets_.size(); ++i) offsets_[i] += offsets_[i - 1];
  edges_.resize(raw_.size());
  std::vector<std::size_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (const auto& [u, e] : raw_) edges_[fill[static_cast<std::size_t>(u)]++] = e;
  raw_.clear();
  raw_.shrink_to_fit();
}

}  // namespace uavplan::planning::detail
