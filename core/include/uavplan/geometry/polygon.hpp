#pragma once
// Simple polygons in the ground plane: the operating area of a field given by
// three or more corners (cost-model.md "Frame and path", sections 4b and 7).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "uavplan/geometry/vec.hpp"

namespace uavplan::geometry {

using Polygon = std::vector<Vec2>;

/// The smallest axis-aligned box around the vertices: (min corner, max corner).
[[nodiscard]] std::pair<Vec2, Vec2> bounding_box(const Polygon& polygon);

/// Twice the signed area (positive when counter-clockwise).
[[nodiscard]] double twice_signed_area(const Polygon& polygon);

/// The reflex corners of a simple polygon (interior angle over 180
/// degrees), each moved `inset` metres into the polygon along its bisector:
/// where a shortest way round a concave field bends. Empty when convex.
[[nodiscard]] std::vector<Vec2> reflex_corners(const Polygon& polygon, double inset);

/// Why `polygon` is not a simple polygon with an area (fewer than 3
/// vertices, a repeated vertex, all collinear, or two edges that cross or
/// touch other than at their shared vertex); nullopt when it is one.
[[nodiscard]] std::optional<std::string> simple_polygon_problem(const Polygon& polygon);

/// Point in the closed polygon (the boundary counts as inside).
[[nodiscard]] bool contains(const Polygon& polygon, const Vec2& p);

/// Horizontal distance from `p` to the polygon: 0 inside or on it.
[[nodiscard]] double distance_outside(const Polygon& polygon, const Vec2& p);

/// The point of the polygon's boundary nearest `p` (inside or out). Not empty.
[[nodiscard]] Vec2 nearest_on_boundary(const Polygon& polygon, const Vec2& p);

/// Whether the whole closed segment a -> b lies in the closed polygon:
/// exact, not sampled. When it does not, `*outside` (if given) gets a point
/// of the segment that is outside.
[[nodiscard]] bool segment_inside(const Polygon& polygon, const Vec2& a, const Vec2& b, Vec2* outside = nullptr);

/// The outline of a counter-clockwise polygon widened by `distance` (the
/// points `distance` away from it): each edge moved out, an arc of
/// `arc_steps` pieces round each convex corner, the offset edges meeting
/// straight at a reflex one. As drawn in the outputs, open (no repeated
/// closing vertex).
[[nodiscard]] std::vector<Vec2> widened_outline(const Polygon& polygon, double distance, int arc_steps = 8);

}  // namespace uavplan::geometry
