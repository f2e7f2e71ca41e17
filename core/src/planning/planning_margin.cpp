#include "uavplan/planning/planning_margin.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace uavplan::planning {

double planning_margin_m(const mission::Mission& mission) {
  const auto it = mission.planner.params.find("margin");
  if (it == mission.planner.params.end() || it->second == 0) return 0.0;
  return std::max(0.0, mission.vehicle.warn_clearance_m);
}

namespace {

// How much wider tree `c` may grow before start or goal would lie inside
// its safety radius: a start beside a tree must stay outside the wider one,
// or every path would pay for leaving it.
double room_beside_ends(const mission::Mission& m, const world::Cylinder& c) {
  double room = INFINITY;
  for (const Vec3& end : {m.start, m.goal}) {
    if (end.z() >= c.top_z() + m.vehicle.safety_radius_m) continue;  // above the tree
    room = std::min(room, (end.head<2>() - c.center).norm() - c.radius - m.vehicle.safety_radius_m - 0.01);
  }
  return std::max(0.0, room);
}

// The same for a building: how far its safety margin may grow before start
// or goal would lie inside it.
double room_beside_ends(const mission::Mission& m, const world::Prism& b) {
  double room = INFINITY;
  for (const Vec3& end : {m.start, m.goal})
    room = std::min(room, world::segment_signed_distance(b, end, end) - m.vehicle.safety_radius_m - 0.01);
  return std::max(0.0, room);
}

double shortest(const std::vector<ReferenceRoute>& routes) {
  return routes.empty() ? std::numeric_limits<double>::infinity() : routes.front().length_2d_m;
}

SearchedMission with_margin(const mission::Mission& mission, double margin, std::vector<ReferenceRoute> routes,
                            std::optional<std::vector<ReferenceRoute>> hard) {
  if (routes.empty() && hard) routes = *hard;
  return {widened_mission(mission, margin), margin, std::move(routes), std::move(hard)};
}

}  // namespace

mission::Mission widened_mission(const mission::Mission& mission, double margin) {
  mission::Mission searched = mission;
  if (margin <= 0) return searched;
  for (auto& tree : searched.world.obstacles) tree.radius += std::min(margin, room_beside_ends(mission, tree));
  for (auto& building : searched.world.prisms)
    building.buffer_m += std::min(margin, room_beside_ends(mission, building));
  return searched;
}

namespace {
bool past(const RouteOptions& o) { return o.deadline && std::chrono::steady_clock::now() >= *o.deadline; }
}  // namespace

SearchedMission searched_mission(const mission::Mission& mission, bool with_routes) {
  // Routes round thousands of trees take up to a second a set: they may use
  // kRouteShare of the deadline, and the search has the rest. Past it the
  // bisection below keeps the widest margin it has found within the budget.
  RouteOptions o;
  o.deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(kRouteShare * mission.planner.deadline_s));
  const double asked = planning_margin_m(mission);
  if (asked <= 0) {
    if (!with_routes) return {mission, 0.0, {}, std::nullopt};
    auto routes = reference_routes(mission, o);
    return {mission, 0.0, routes, routes};
  }
  std::vector<ReferenceRoute> wide = reference_routes(widened_mission(mission, asked), o);
  // No route at the hard radius is shorter than the straight line: a wide
  // route within the budget of it needs no other (the large maps' case).
  const double straight = (mission.goal - mission.start).head<2>().norm();
  if (shortest(wide) <= (1 + kMarginRouteBudget) * straight)
    return with_margin(mission, asked, std::move(wide), std::nullopt);
  const std::vector<ReferenceRoute> hard = reference_routes(mission, o);
  const double limit = (1 + kMarginRouteBudget) * shortest(hard);
  if (hard.empty() || shortest(wide) <= limit) return with_margin(mission, asked, std::move(wide), hard);
  // The widest margin within the budget: the shortest route grows with the
  // margin (wider trees only take ways away), so bisect, to 1 cm.
  double lo = 0, hi = asked;
  std::vector<ReferenceRoute> kept = hard;
  while (hi - lo > 0.01 && !past(o)) {
    const double mid = 0.5 * (lo + hi);
    auto routes = reference_routes(widened_mission(mission, mid), o);
    if (shortest(routes) <= limit)
      lo = mid, kept = std::move(routes);
    else
      hi = mid;
  }
  return with_margin(mission, lo, std::move(kept), hard);
}

bool margin_cost_too_high(const mission::Mission& mission, double flown_length_m,
                          const std::vector<ReferenceRoute>* hard_routes) {
  if (planning_margin_m(mission) <= 0) return false;
  const double allowed = 1 + 2 * kMarginRouteBudget;
  // No route is shorter than the straight line: within the allowance of it,
  // no route needs computing (the large maps' case).
  if (flown_length_m <= allowed * (mission.goal - mission.start).norm()) return false;
  return flown_length_m > allowed * shortest(hard_routes ? *hard_routes : reference_routes(mission));
}

bool keep_margin_result(const cost::CostBreakdown& with_margin, const cost::CostBreakdown& hard) {
  if (!hard.flyable) return true;
  if (!with_margin.flyable) return false;
  return with_margin.J_total <= (1 + kMarginRouteBudget) * hard.J_total;
}

}  // namespace uavplan::planning
