#include "uavplan/planning/planning_margin.hpp"

#include <algorithm>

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
}  // namespace

mission::Mission searched_mission(const mission::Mission& mission) {
  mission::Mission searched = mission;
  const double margin = planning_margin_m(mission);
  if (margin <= 0) return searched;
  for (auto& tree : searched.world.obstacles) tree.radius += std::min(margin, room_beside_ends(mission, tree));
  return searched;
}

}  // namespace uavplan::planning
