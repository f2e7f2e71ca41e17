#include "uavplan/planning/path_problem.hpp"

#include <array>

#include "uavplan/planning/waypoint_acceptance.hpp"

namespace uavplan::planning {

namespace {
// Paths up to 64 waypoints (the common case) on the stack, longer ones (up
// to mission::limits::kMaxWaypoints) on the heap.
constexpr std::size_t kStackPoints = 66;
}  // namespace

PathProblem::PathProblem(const mission::Mission& mission, const cost::CostModel& cost, int waypoints)
    : cost_(&cost),
      start_(mission.start),
      goal_(mission.goal),
      waypoints_(waypoints),
      acceptance_radius_m_(mission.vehicle.acceptance_radius_m),
      area_weight_(mission.weights.task) {
  if (auto outline = mission.world.area.outline(); !geometry::reflex_corners(outline, 0).empty())
    concave_area_ = std::move(outline);
  const auto& area = mission.world.area;
  for (int i = 0; i < waypoints; ++i) {
    lower_.insert(lower_.end(), {area.x_min_m, area.y_min_m, 0.0});
    upper_.insert(upper_.end(), {area.x_max_m, area.y_max_m, area.height_m});
  }
}

double PathProblem::evaluate(const double* x) const {
  const auto n = static_cast<std::size_t>(waypoints_) + 2;
  // The inner loop of every optimiser: no allocation for mission-sized paths.
  std::array<Vec3, kStackPoints> stack;
  std::vector<Vec3> heap;
  Vec3* p = stack.data();
  if (n > kStackPoints) {
    heap.resize(n);
    p = heap.data();
  }
  p[0] = start_;
  for (std::size_t i = 0; i < static_cast<std::size_t>(waypoints_); ++i)
    p[i + 1] = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  p[n - 1] = goal_;
  // Scored as flown: waypoints inside the acceptance radius merged.
  const std::size_t flown = merge_within_acceptance(p, n, acceptance_radius_m_);
  return cost_->objective(p, flown) + corner_cut_penalty(p, flown);
}

double PathProblem::corner_cut_penalty(const Vec3* p, std::size_t n) const {
  if (concave_area_.empty()) return 0.0;
  double penalty = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    Vec2 out;
    if (!geometry::segment_inside(concave_area_, p[j].head<2>(), p[j + 1].head<2>(), &out))
      penalty += area_weight_ * (1 + geometry::distance_outside(concave_area_, out));
  }
  return penalty;
}

std::vector<double> PathProblem::initial_guess() const {
  std::vector<double> x;
  for (int i = 1; i <= waypoints_; ++i) {
    const Vec3 p = start_ + (goal_ - start_) * (static_cast<double>(i) / (waypoints_ + 1));
    x.insert(x.end(), {p.x(), p.y(), p.z()});
  }
  return x;
}

Path PathProblem::to_path(const double* x) const {
  Path path{start_};
  for (int i = 0; i < waypoints_; ++i) path.emplace_back(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  path.push_back(goal_);
  return path;
}

}  // namespace uavplan::planning
