#include "uavplan/planning/reference_routes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <queue>
#include <tuple>

#include "uavplan/geometry/polygon.hpp"
#include "uavplan/world/prism.hpp"

namespace uavplan::planning {

namespace {

constexpr double kTwoPi = 2 * M_PI;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A building's corner circle is at least this wide (r_safe may be 0), and
// its footprint is cleared to this much less than its reach (rounding of
// the tangent points, which lie on the widened outline itself).
constexpr double kMinPrismReachM = 1e-3;
constexpr double kPrismTolerance = 1e-7;

struct Circle {
  Vec2 c;
  double r;
};

// A uniform grid over circle centres, for "which circles can this segment touch".
class CircleIndex {
 public:
  explicit CircleIndex(const std::vector<Circle>& circles) : circles_(circles) {
    if (circles.empty()) return;
    double x_hi = -kInf, y_hi = -kInf;
    x0_ = y0_ = kInf;
    for (const auto& c : circles) {
      max_r_ = std::max(max_r_, c.r);
      x0_ = std::min(x0_, c.c.x()), y0_ = std::min(y0_, c.c.y());
      x_hi = std::max(x_hi, c.c.x()), y_hi = std::max(y_hi, c.c.y());
    }
    const double n = static_cast<double>(circles.size());
    cell_ = std::max({2 * max_r_, std::max(x_hi - x0_, y_hi - y0_) / std::sqrt(n), 1e-3});
    cols_ = static_cast<long>((x_hi - x0_) / cell_) + 1;
    rows_ = static_cast<long>((y_hi - y0_) / cell_) + 1;
    cells_.resize(static_cast<std::size_t>(cols_ * rows_));
    for (std::size_t k = 0; k < circles.size(); ++k) cells_[index(circles[k].c)].push_back(k);
  }

  // visit(k) for every circle whose centre lies within max_r of the segment
  // a..b (and maybe a few more); stops when visit returns false. Walks the
  // cells along the segment rather than its bounding box, so that a long
  // diagonal costs its length, not its area.
  template <class F>
  bool each_near(const Vec2& a, const Vec2& b, F&& visit) const {
    if (circles_.empty()) return true;
    const double length = (b - a).norm();
    const auto steps = static_cast<long>(std::ceil(length / (0.5 * cell_)));
    long last_i0 = -1, last_j0 = -1;
    for (long s = 0; s <= steps; ++s) {
      const Vec2 p = steps == 0 ? a : Vec2(a + (static_cast<double>(s) / static_cast<double>(steps)) * (b - a));
      // The cells within max_r + half a step of p: a 3 x 3 block (cells are >= 2 max_r).
      const long i0 = col(p.x() - cell_), i1 = col(p.x() + cell_), j0 = row(p.y() - cell_), j1 = row(p.y() + cell_);
      if (i0 == last_i0 && j0 == last_j0) continue;  // the same block as the step before
      last_i0 = i0, last_j0 = j0;
      for (long j = j0; j <= j1; ++j)
        for (long i = i0; i <= i1; ++i)
          for (std::size_t k : cells_[static_cast<std::size_t>(j * cols_ + i)])
            if (!visit(k)) return false;
    }
    return true;
  }

  // The k nearest circles to p (by centre), found ring by ring on the grid.
  std::vector<int> nearest(const Vec2& p, std::size_t k) const {
    std::vector<int> found;
    const long ci = col(p.x()), cj = row(p.y());
    for (long ring = 0; ring <= std::max(cols_, rows_); ++ring) {
      for (long j = cj - ring; j <= cj + ring; ++j)
        for (long i = ci - ring; i <= ci + ring; ++i) {
          if (std::max(std::abs(i - ci), std::abs(j - cj)) != ring || i < 0 || j < 0 || i >= cols_ || j >= rows_)
            continue;
          for (std::size_t c : cells_[static_cast<std::size_t>(j * cols_ + i)]) found.push_back(static_cast<int>(c));
        }
      // Everything within `ring` cells is in; one ring more covers the corners.
      if (found.size() > k + 1 && ring >= 1) break;
    }
    return found;
  }

 private:
  long clampi(double v, long n) const {
    return v < 0 ? 0 : v >= static_cast<double>(n - 1) ? n - 1 : static_cast<long>(v);
  }
  long col(double x) const { return clampi(std::floor((x - x0_) / cell_), cols_); }
  long row(double y) const { return clampi(std::floor((y - y0_) / cell_), rows_); }
  std::size_t index(const Vec2& p) const { return static_cast<std::size_t>(row(p.y()) * cols_ + col(p.x())); }

  const std::vector<Circle>& circles_;
  double x0_ = 0, y0_ = 0, cell_ = 1, max_r_ = 0;
  long cols_ = 0, rows_ = 0;
  std::vector<std::vector<std::size_t>> cells_;
};

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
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

// The circles a route can touch: one of each set of identical circles (a
// tree given twice), and none whose whole rim lies inside the others (inside
// a bigger one, or in the middle of a clump). A way that enters a dropped
// circle must cross its rim inside another circle, so the routes are the
// same, and the graph is built on the outline of each clump alone: a clump
// of 2,000 trees is its rim, 10,000 copies of a tree one tree (issue 18).
std::vector<Circle> visible_circles(std::vector<Circle> circles) {
  std::sort(circles.begin(), circles.end(), [](const Circle& a, const Circle& b) {
    return std::tie(a.c.x(), a.c.y(), a.r) < std::tie(b.c.x(), b.c.y(), b.r);
  });
  circles.erase(std::unique(circles.begin(), circles.end(),
                            [](const Circle& a, const Circle& b) { return a.c == b.c && a.r == b.r; }),
                circles.end());
  const CircleIndex index(circles);
  std::vector<Circle> kept;
  std::vector<std::pair<double, double>> arcs;
  for (std::size_t k = 0; k < circles.size(); ++k) {
    const Circle& ck = circles[k];
    arcs.clear();
    const bool rim_free = index.each_near(ck.c, ck.c, [&](std::size_t j) {
      if (j == k) return true;
      const Circle& cj = circles[j];
      const double d = (cj.c - ck.c).norm();
      if (d >= ck.r + cj.r || d + cj.r <= ck.r) return true;  // apart, or j inside k
      if (d + ck.r <= cj.r) return false;                     // k inside j
      arcs.push_back({std::atan2(cj.c.y() - ck.c.y(), cj.c.x() - ck.c.x()),
                      std::acos(std::clamp((ck.r * ck.r + d * d - cj.r * cj.r) / (2 * ck.r * d), -1.0, 1.0))});
      return true;
    });
    if (rim_free && !covers_circle(arcs)) kept.push_back(ck);
  }
  return kept;
}

struct Edge {
  int to;
  double w;
  int circle;   // -1: a straight segment; else the arc's circle
  double from;  // arc: start angle
  double span;  // arc: signed span (ccw positive)
};

class TangentGraph {
 public:
  // With a corridor, only the circles within `corridor_m` of it get tangent
  // nodes (all of them, exactly joined); every circle still blocks.
  TangentGraph(const mission::Mission& m, const RouteOptions& o, const std::vector<Vec2>* corridor = nullptr,
               double corridor_m = 0)
      : area_(m.world.area.outline()) {
    const double r_safe = m.vehicle.safety_radius_m;
    const auto agl = [&](const Vec3& p) { return p.z() - m.world.terrain.height_at(p.x(), p.y()); };
    const double route_agl = o.flight_agl_m.value_or(std::max(agl(m.start), agl(m.goal)));
    for (const auto& c : m.world.obstacles)
      if (c.height + r_safe > route_agl) circles_.push_back({c.center, c.radius + r_safe + o.margin_m});
    circles_ = visible_circles(std::move(circles_));
    vertex_of_.assign(circles_.size(), -1);
    add_prisms(m, o, route_agl);
    index_ = std::make_unique<CircleIndex>(circles_);
    start_ = m.start.head<2>();
    goal_ = m.goal.head<2>();
    active_.assign(circles_.size(), corridor == nullptr);
    if (corridor)
      for (std::size_t i = 0; i + 1 < corridor->size(); ++i)
        for (std::size_t k = 0; k < circles_.size(); ++k)
          if (!active_[k] &&
              segment_distance(circles_[k].c, (*corridor)[i], (*corridor)[i + 1]) < corridor_m + circles_[k].r)
            active_[k] = true;
    exact_ = static_cast<std::size_t>(std::count(active_.begin(), active_.end(), true)) <= o.full_graph_limit;
    build(o);
  }

  // A* from node 0 (start) to node 1 (goal) with per-circle weights (each
  // >= 1, so the straight-line distance to the goal stays admissible).
  std::optional<std::vector<int>> shortest(const std::vector<double>& circle_factor, double& length) const {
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

  // The last route as a flyable 2-D polyline: arcs become tangent corners.
  std::vector<Vec2> polyline() const {
    std::vector<Vec2> out{pos_[0]};
    for (const auto& [u, e] : route_) {
      const Edge& edge = edges_[static_cast<std::size_t>(e)];
      if (edge.circle >= 0) {
        const Circle& c = circles_[static_cast<std::size_t>(edge.circle)];
        // Pieces of at most 30 degrees: each corner sits at most 1.035 r off the
        // circle's centre, and the polyline is at most 2.4 % longer than the arc.
        const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(edge.span) / (M_PI / 6))));
        const double step = edge.span / pieces;
        for (int i = 0; i < pieces; ++i) {
          const double mid = edge.from + (i + 0.5) * step;
          const double reach = c.r / std::cos(0.5 * std::abs(step));  // where the two tangents meet
          out.push_back(c.c + reach * Vec2(std::cos(mid), std::sin(mid)));
        }
      }
      out.push_back(pos_[static_cast<std::size_t>(edge.to)]);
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
    kept.push_back(out.back());
    return kept;
  }

  // Fewer corners: from each kept point, the farthest later one in sight
  // with the circles shrunk by half the margin (so the route keeps at least
  // half of it). Corners of tiny arcs go, and on a large map the detours of
  // the nearest-neighbour graph; the route stays clear. Quadratic in the
  // route's corners at worst, each check a walk along one segment.
  std::vector<Vec2> shortcut(const std::vector<Vec2>& route, double margin) const {
    std::vector<Vec2> out{route.front()};
    std::size_t i = 0;
    while (i + 1 < route.size()) {
      std::size_t j = i + 1;
      for (std::size_t k = route.size() - 1; k > i + 1; --k)
        if (clear(route[i], route[k], -1, -1, 0.5 * margin)) {
          j = k;
          break;
        }
      out.push_back(route[j]);
      i = j;
    }
    return out;
  }

  [[nodiscard]] std::size_t circle_count() const { return circles_.size(); }
  [[nodiscard]] bool exact() const { return exact_; }
  // How many of the field's reflex corners the last route turns at.
  [[nodiscard]] int field_corners_on_route() const {
    return static_cast<int>(std::count_if(route_.begin(), route_.end(), [&](const std::pair<int, int>& step) {
      const int to = edges_[static_cast<std::size_t>(step.second)].to;
      return std::find(field_corners_.begin(), field_corners_.end(), to) != field_corners_.end();
    }));
  }

 private:
  bool clear(const Vec2& a, const Vec2& b, int skip1, int skip2, double shrink = 0) const {
    const bool free = index_->each_near(a, b, [&](std::size_t k) {
      if (static_cast<int>(k) == skip1 || static_cast<int>(k) == skip2) return true;
      if (vertex_of_[k] >= 0) return true;  // a building's corner: its footprint decides (below)
      return segment_distance(circles_[k].c, a, b) >= circles_[k].r - shrink - 1e-9;
    });
    return free && clear_of_prisms(a, b, shrink) && geometry::segment_inside(area_, a, b);
  }

  // Every blocking building's footprint at least its reach (r_safe +
  // margin) from the segment, less `shrink`; exact (world::footprint_distance).
  bool clear_of_prisms(const Vec2& a, const Vec2& b, double shrink = 0) const {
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
  // (r_safe + margin) is the union of the footprint, a band of width R
  // along each edge and a disk of radius R at each corner. A shortest way
  // round it bends only on the disks of its convex corners, within each
  // corner's normal cone (elsewhere the disk lies inside the widened
  // footprint): so each convex corner is a circle of the graph with the
  // rest of its rim blocked, and every edge and node is checked against
  // the footprints exactly. Reflex corners get no circle. The graph stays
  // exact (the widened footprint's outline is made of those arcs and of the
  // bitangents of neighbouring corners, which are the offset edges).
  void add_prisms(const mission::Mission& m, const RouteOptions& o, double route_agl) {
    const double r_safe = m.vehicle.safety_radius_m;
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

  // A point no building's widened footprint holds.
  bool point_clear_of_prisms(const Vec2& q) const { return clear_of_prisms(q, q); }

  // A point of circle k at angle t: free of the other circles (its blocked
  // intervals) and inside the area.
  bool on_circle_free(int k, double t) const {
    for (const auto& [centre, half] : blocked_[static_cast<std::size_t>(k)])
      if (angular_distance(t, centre) < half) return false;
    if (near_prism_[static_cast<std::size_t>(k)] && !point_clear_of_prisms(on(k, t))) return false;
    return !near_edge_[static_cast<std::size_t>(k)] || geometry::contains(area_, on(k, t));
  }

  static double angular_distance(double a, double b) {
    const double d = std::fmod(std::abs(a - b), kTwoPi);
    return d > M_PI ? kTwoPi - d : d;
  }

  // For each circle, the arcs the others cover (centre angle, half width),
  // and whether it reaches the area's edge: what every point and arc on it
  // is then checked against, without a search.
  void find_overlaps() {
    blocked_.assign(circles_.size(), {});
    near_edge_.assign(circles_.size(), false);
    near_prism_.assign(circles_.size(), false);
    for (std::size_t k = 0; k < circles_.size(); ++k) {
      const Circle& ck = circles_[k];
      index_->each_near(ck.c, ck.c, [&](std::size_t j) {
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
        const double half = std::acos(std::clamp((ck.r * ck.r + d * d - cj.r * cj.r) / (2 * ck.r * d), -1.0, 1.0));
        blocked_[k].push_back({std::atan2(cj.c.y() - ck.c.y(), cj.c.x() - ck.c.x()), half});
        return true;
      });
      for (std::size_t e = 0; e < area_.size() && !near_edge_[k]; ++e)
        near_edge_[k] = segment_distance(ck.c, area_[e], area_[(e + 1) % area_.size()]) <= ck.r;
      if (!near_edge_[k] && !geometry::contains(area_, ck.c)) near_edge_[k] = true;  // outside: check each point
      if (cone_[k].second > 0) blocked_[k].push_back(cone_[k]);  // a building's corner: only its cone is free
      for (const auto& p : prisms_)
        if (!near_prism_[k] && world::footprint_distance(p.footprint, ck.c, ck.c) < ck.r + p.reach)
          near_prism_[k] = true;
    }
  }

  // The arc of circle k from ta over span (ccw) misses every blocked interval.
  bool arc_free(int k, double ta, double span) const {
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

  Vec2 on(int k, double t) const {
    const Circle& c = circles_[static_cast<std::size_t>(k)];
    return c.c + c.r * Vec2(std::cos(t), std::sin(t));
  }

  int node(int k, double t) {
    pos_.push_back(on(k, t));
    const int id = static_cast<int>(pos_.size()) - 1;
    angles_[static_cast<std::size_t>(k)].push_back({std::fmod(std::fmod(t, kTwoPi) + kTwoPi, kTwoPi), id});
    return id;
  }

  void edge(int a, int b, double w, int circle = -1, double from = 0, double span = 0) {
    raw_.push_back({a, {b, w, circle, from, span}});
    raw_.push_back({b, {a, w, circle, from + span, -span}});
  }

  // Tangents from the point node `id` (start, goal, a reflex corner) to the
  // circles near it.
  void join_point(int id, std::size_t neighbours) {
    const Vec2 p = pos_[static_cast<std::size_t>(id)];
    for (int k : partners(p, -1, neighbours)) {
      const Circle& c = circles_[static_cast<std::size_t>(k)];
      const double d = (p - c.c).norm();
      if (d <= c.r) continue;
      const double base = std::atan2(p.y() - c.c.y(), p.x() - c.c.x()), a = std::acos(c.r / d);
      for (double t : {base + a, base - a}) {
        const Vec2 q = on(k, t);
        if (on_circle_free(k, t) && clear(p, q, k, -1)) edge(id, node(k, t), (q - p).norm());
      }
    }
  }

  // The circles a node at p or circle k is joined to.
  std::vector<int> partners(const Vec2& p, int self, std::size_t neighbours) const {
    std::vector<int> all;
    if (exact_ || circles_.size() <= neighbours) {
      for (std::size_t k = 0; k < circles_.size(); ++k)
        if (active_[k] && static_cast<int>(k) != self) all.push_back(static_cast<int>(k));
      return all;
    }
    // Nearest by surface distance, among the candidates the grid gives.
    all = index_->nearest(p, neighbours + 1);
    const auto gap = [&](int k) {
      return (circles_[static_cast<std::size_t>(k)].c - p).norm() - circles_[static_cast<std::size_t>(k)].r;
    };
    const std::size_t keep = std::min(all.size(), neighbours + 1);
    std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(keep) - 1, all.end(),
                     [&](int a, int b) { return gap(a) < gap(b); });
    all.resize(keep);
    all.erase(std::remove(all.begin(), all.end(), self), all.end());
    return all;
  }

  void build(const RouteOptions& o) {
    find_overlaps();
    angles_.resize(circles_.size());
    pos_ = {start_, goal_};
    if (clear(start_, goal_, -1, -1)) edge(0, 1, (goal_ - start_).norm());
    const auto n_near = static_cast<std::size_t>(std::max(o.neighbours, 1));
    for (int end = 0; end < 2; ++end) join_point(end, 4 * n_near);
    // A concave field's reflex corners, 1 cm inside: a shortest way round
    // the field's own edge bends there (issue 15), so each is a node joined
    // to start, goal, the other corners and the circles' tangent points.
    std::vector<int> corners;
    for (const Vec2& q : geometry::reflex_corners(area_, kReflexCornerInsetM)) {
      if (!geometry::contains(area_, q) || !point_clear_of_prisms(q) ||
          !index_->each_near(q, q, [&](std::size_t k) { return (q - circles_[k].c).norm() >= circles_[k].r; }))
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
      join_point(id, 4 * n_near);
    }
    for (int i = 0; i < static_cast<int>(circles_.size()); ++i)
      if (active_[static_cast<std::size_t>(i)])
        for (int j : partners(circles_[static_cast<std::size_t>(i)].c, i, n_near)) {
          if (exact_ && j < i) continue;  // each pair once in the full graph
          const Circle &ci = circles_[static_cast<std::size_t>(i)], &cj = circles_[static_cast<std::size_t>(j)];
          const double d = (cj.c - ci.c).norm();
          if (d < 1e-12) continue;
          const double base = std::atan2(cj.c.y() - ci.c.y(), cj.c.x() - ci.c.x());
          for (int sign : {1, -1}) {  // outer (same side) and inner (crossing) tangents
            const double rr = (ci.r - sign * cj.r) / d;
            if (std::abs(rr) > 1) continue;
            const double a = std::acos(rr);
            for (double s : {a, -a}) {
              const double t1 = base + s, t2 = sign == 1 ? t1 : t1 + M_PI;
              const Vec2 p = on(i, t1), q = on(j, t2);
              if (on_circle_free(i, t1) && on_circle_free(j, t2) && clear(p, q, i, j))
                edge(node(i, t1), node(j, t2), (q - p).norm());
            }
          }
        }
    // Arcs between neighbouring tangent points on each circle.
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
    offsets_.assign(pos_.size() + 1, 0);
    for (const auto& [u, e] : raw_) ++offsets_[static_cast<std::size_t>(u) + 1];
    for (std::size_t i = 1; i < offsets_.size(); ++i) offsets_[i] += offsets_[i - 1];
    edges_.resize(raw_.size());
    std::vector<std::size_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (const auto& [u, e] : raw_) edges_[fill[static_cast<std::size_t>(u)]++] = e;
    raw_.clear();
    raw_.shrink_to_fit();
  }

  geometry::Polygon area_;
  std::vector<Circle> circles_;
  std::unique_ptr<CircleIndex> index_;
  Vec2 start_, goal_;
  bool exact_ = true;
  std::vector<bool> active_;
  std::vector<Vec2> pos_;
  std::vector<int> field_corners_;  // the nodes at the field's reflex corners
  // Edges by node (CSR): node u's are edges_[offsets_[u] .. offsets_[u+1]).
  // Built from raw_ once: one allocation, not one per node.
  std::vector<std::pair<int, Edge>> raw_;
  std::vector<std::size_t> offsets_;
  std::vector<Edge> edges_;
  std::vector<std::vector<std::pair<double, int>>> angles_;
  std::vector<std::vector<std::pair<double, double>>> blocked_;
  std::vector<bool> near_edge_;
  // The buildings that block, each footprint with its reach and box.
  struct PrismShape {
    geometry::Polygon footprint;
    double reach;
    Vec2 lo, hi;
  };
  std::vector<PrismShape> prisms_;
  std::vector<int> vertex_of_;                   // per circle: the building whose corner it is, or -1
  std::vector<std::pair<double, double>> cone_;  // per circle: the blocked rest of a corner's rim
  std::vector<bool> near_prism_;                 // per circle: a building's widened footprint reaches it
  mutable std::vector<std::pair<int, int>> route_;
};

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

// The 2-D route lifted to the band: height above the terrain going linearly
// from the start's to the goal's along the route, with points added where
// the terrain bends (follow_terrain).
Path lift(const mission::Mission& m, const std::vector<Vec2>& route_2d) {
  std::vector<Vec2> route;
  for (std::size_t i = 0; i < route_2d.size(); ++i) {
    if (i > 0) follow_terrain(m, route_2d[i - 1], route_2d[i], 0, route);
    route.push_back(route_2d[i]);
  }
  const auto agl = [&](const Vec3& p) { return p.z() - m.world.terrain.height_at(p.x(), p.y()); };
  const double h0 = agl(m.start), h1 = agl(m.goal);
  double total = 0;
  for (std::size_t i = 1; i < route.size(); ++i) total += (route[i] - route[i - 1]).norm();
  Path out;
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

}  // namespace

namespace {

std::vector<ReferenceRoute> routes_on(const mission::Mission& m, const RouteOptions& o, const TangentGraph& graph);

}  // namespace

std::vector<ReferenceRoute> reference_routes(const mission::Mission& m, const RouteOptions& o) {
  TangentGraph graph(m, o);
  if (graph.exact()) return routes_on(m, o, graph);
  // A large map: the nearest-neighbour graph finds the corridor, then the
  // exact graph of the circles near it (every circle still blocking) the
  // route inside it. Near-optimal: the optimum may leave the corridor.
  RouteOptions first = o;
  first.count = 1;
  const auto rough = routes_on(m, first, graph);
  // No way on the nearest-neighbour graph is no proof: round a clump, the
  // way joins circles that are not each other's nearest. The exact graph of
  // the circles near the straight line decides then.
  std::vector<Vec2> corridor{m.start.head<2>(), m.goal.head<2>()};
  if (!rough.empty()) {
    corridor.clear();
    for (const Vec3& p : rough.front().polyline) corridor.push_back(p.head<2>());
  }
  for (double width : {30.0, 15.0}) {
    const TangentGraph near(m, o, &corridor, width);
    if (!near.exact()) continue;  // still too many circles: a narrower corridor
    auto refined = routes_on(m, o, near);
    for (auto& r : refined) r.exact = false;
    if (!refined.empty()) return refined;
  }
  return rough.empty() ? rough : routes_on(m, o, graph);
}

namespace {

std::vector<ReferenceRoute> routes_on(const mission::Mission& m, const RouteOptions& o, const TangentGraph& graph) {
  std::vector<ReferenceRoute> routes;
  std::vector<double> factor(graph.circle_count(), 1.0);
  for (int r = 0; r < o.count; ++r) {
    double length = 0;
    const auto used = graph.shortest(factor, length);
    if (!used) break;
    ReferenceRoute route;
    route.polyline = lift(m, o.margin_m > 0 ? graph.shortcut(graph.polyline(), o.margin_m) : graph.polyline());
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
  if (corners <= n) {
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

std::optional<int> waypoints_for(const std::vector<ReferenceRoute>& routes) {
  if (routes.empty()) return std::nullopt;
  // Two to spare: the energy-aware optimum, the planning margin and the
  // terrain may bend the path where the shortest route does not (a spare
  // waypoint costs nothing: it can lie on a straight segment).
  const auto corners = static_cast<int>(routes.front().polyline.size()) - 2;
  return std::clamp(corners + 2, 3, 64);
}

}  // namespace uavplan::planning
