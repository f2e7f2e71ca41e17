#pragma once
// Reference routes around the obstacles, from the tangent visibility graph:
// nodes are the start, the goal and the tangent points of every free
// start/goal-to-circle tangent and circle-to-circle bitangent; edges are
// those tangent segments and the arcs between neighbouring tangent points on
// each circle (circles: r_k + r_safe + margin). Dijkstra gives the shortest
// route; on flat terrain with the trees above the band, with margin 0, its
// length is the exact optimum of energy-ignored planning. Further routes
// come from penalising the circles the earlier ones touch, so they pass the
// trees on other sides (other homotopy classes, where the map has them).
//
// Large maps: with more than `full_graph_limit` circles each circle is only
// joined to the `neighbours` nearest circles it sees (a free bitangent to
// each), which keeps the graph linear in size; the route is then
// near-optimal rather than exact (`exact` says which), and refined in the
// exact graph of a corridor round it where that has few enough circles.
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::planning {

struct RouteOptions {
  int count = 3;  ///< routes wanted
  /// Beyond r + r_safe: by default the search's tracking allowance
  /// (cost::CostModel::kTrackingAllowanceM) and 5 cm, so that a route
  /// seeds the swarm free of the trees its objective keeps off.
  double margin_m = 0.2;
  std::size_t full_graph_limit = 1500;  ///< circles up to which every pair is joined
  int neighbours = 8;                   ///< on larger maps: bitangents to this many circles in sight (per octant: 1)
  /// Past it, a large map's route is not refined further (nor are more
  /// routes looked for): the route found so far stands. The exact graph
  /// ignores it, and so does the search that proves no route exists.
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// Height above the terrain the route is flown at, for which trees block
  /// (height + r_safe above it). Default: the higher of start and goal.
  std::optional<double> flight_agl_m;
};

/// A concave field's reflex corners are graph nodes this far inside the
/// field, so that a route through one stays inside; a route is so at most
/// twice this longer per corner it turns at than the true shortest way.
inline constexpr double kReflexCornerInsetM = 0.01;

struct ReferenceRoute {
  double length_2d_m = 0;  ///< along the tangent segments and the arcs (exact)
  Path polyline;           ///< flyable: arcs replaced by tangent corners outside the circles
  bool exact = true;       ///< the full graph was used
  int field_corners = 0;   ///< reflex corners of the field it turns at (kReflexCornerInsetM inside)
};

/// Empty when no route exists (start and goal separated by obstacles or the
/// area's edge). Throws nothing; bounded in time and memory by the options.
std::vector<ReferenceRoute> reference_routes(const mission::Mission& mission, const RouteOptions& options = {});

/// The N inner waypoints of a decision vector that follow `route`: every
/// corner kept while N allows, extra points spread over the long segments.
std::vector<double> route_to_decision(const ReferenceRoute& route, int waypoints);

/// Why no path can exist (the obstacles that rise above the band, with the
/// area's edge, separate start and goal); nullopt when a route exists.
std::optional<std::string> no_route_reason(const mission::Mission& mission);

/// For `waypoints: auto` (the default): the corners of the shortest route
/// and two more: at least 3, at most `most` (the swarm's memory bound,
/// mission::limits::max_waypoints) and kMaxWaypoints; nullopt when there is
/// no route.
std::optional<int> waypoints_for(const std::vector<ReferenceRoute>& routes, int most);

}  // namespace uavplan::planning
