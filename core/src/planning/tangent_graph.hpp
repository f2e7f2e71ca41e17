#pragma once
// The tangent visibility graph of reference_routes.hpp: nodes are the start,
// the goal, a concave field's reflex corners and the tangent points of every
// free tangent and bitangent; edges are those segments and the arcs between
// neighbouring tangent points on each circle (a tree's, or a building's
// convex corner's). Internal to planning.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "uavplan/geometry/centre_grid.hpp"
#include "uavplan/geometry/polygon.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/reference_routes.hpp"

namespace uavplan::planning::detail {

struct Circle {
  Vec2 c;
  double r;
};

/// The circles of the obstacles that block a route at the options' height:
/// r + r_safe + margin around each tree taller than it.
std::vector<Circle> blocking_circles(const mission::Mission& m, const RouteOptions& o);

/// The circles a route can touch: one of each set of identical circles (a
/// tree given twice), and none whose whole rim lies inside the others.
std::vector<Circle> visible_circles(std::vector<Circle> circles);

/// One piece of a route: a straight segment from `from` to `to`, or an arc of
/// `circle` from angle `from_angle` over `span` (signed, ccw positive).
struct RoutePiece {
  Vec2 from, to;
  int circle = -1;  ///< -1: straight
  double from_angle = 0, span = 0;
};

class TangentGraph {
 public:
  /// With a corridor, only the circles within `corridor_m` of it get tangent
  /// nodes (all of them, exactly joined); every circle still blocks.
  TangentGraph(const mission::Mission& m, const RouteOptions& o, const std::vector<Vec2>* corridor = nullptr,
               double corridor_m = 0);

  /// A* from the start to the goal with per-circle weights (each >= 1, so
  /// the straight line to the goal stays admissible): the circles the route
  /// passes, and its length (the edges' own, not the weighted ones).
  std::optional<std::vector<int>> shortest(const std::vector<double>& circle_factor, double& length) const;

  /// The last route's pieces, start to goal.
  [[nodiscard]] std::vector<RoutePiece> pieces() const;

  /// Whether the segment a..b keeps out of every circle shrunk by `shrink`
  /// (and inside the field).
  [[nodiscard]] bool clear(const Vec2& a, const Vec2& b, double shrink = 0) const {
    return clear(a, b, -1, -1, shrink);
  }

  [[nodiscard]] const std::vector<Circle>& circles() const { return circles_; }
  [[nodiscard]] std::size_t circle_count() const { return circles_.size(); }
  [[nodiscard]] bool exact() const { return exact_; }
  /// How many of the field's reflex corners the last route turns at.
  [[nodiscard]] int field_corners_on_route() const;

 private:
  struct Edge {
    int to;
    double w;
    int circle;   // -1: a straight segment; else the arc's circle
    double from;  // arc: start angle
    double span;  // arc: signed span (ccw positive)
  };

  bool clear(const Vec2& a, const Vec2& b, int skip1, int skip2, double shrink = 0) const;
  bool clear_of_prisms(const Vec2& a, const Vec2& b, double shrink = 0) const;
  bool point_clear_of_prisms(const Vec2& q) const { return clear_of_prisms(q, q); }
  void add_prisms(const mission::Mission& m, const RouteOptions& o);
  bool on_circle_free(int k, double t) const;
  void find_overlaps();
  bool arc_free(int k, double ta, double span) const;
  Vec2 on(int k, double t) const;
  int node(int k, double t);
  void edge(int a, int b, double w, int circle = -1, double from = 0, double span = 0);
  template <class Join>
  void each_partner(const Vec2& p, int self, std::size_t wanted, Join&& join) const;
  void join_point(int id, std::size_t neighbours);
  void join_circles(int i, std::size_t neighbours);
  void add_field_corners(std::size_t neighbours);
  void add_arcs();
  void build(const RouteOptions& o);

  geometry::Polygon area_;
  std::vector<Circle> circles_;
  double max_r_ = 0;
  geometry::CentreGrid grid_;
  Vec2 start_, goal_;
  bool exact_ = true;
  std::vector<bool> active_;
  std::unordered_map<std::uint64_t, bool> joined_;   // pairs tried in the partial graph: an edge made?
  static constexpr std::size_t kCones = 8;           // octants round a node in the partial graph
  static constexpr std::size_t kMaxCandidates = 64;  // tried per node in the partial graph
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

}  // namespace uavplan::planning::detail
