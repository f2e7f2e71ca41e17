#pragma once
// The 2-D polyline a vehicle is given for a tangent-graph route: each arc
// replaced by corners outside its circle, then corners dropped where a
// straight line keeps clear. Internal to planning (reference_routes.cpp).
#include <vector>

#include "tangent_graph.hpp"

namespace uavplan::planning::detail {

/// The route's pieces as a polyline: each arc by the tangents of a
/// circumscribed polygon of pieces of at most `max_piece_rad`, so that
/// every point stays outside the circle.
std::vector<Vec2> corner_polyline(const std::vector<RoutePiece>& pieces, const std::vector<Circle>& circles,
                                  double max_piece_rad);

/// Fewer corners: from each kept point, the farthest later one in sight on
/// `graph` with the circles shrunk by `shrink`.
std::vector<Vec2> shortcut(const TangentGraph& graph, const std::vector<Vec2>& route, double shrink);

}  // namespace uavplan::planning::detail
