#pragma once
// The mission as an optimisation problem: the decision vector is the N inner
// waypoints (x1, y1, z1, ..., xN, yN, zN) in the area box, scored as the
// vehicle flies them: waypoints inside its acceptance radius merged
// (waypoint_acceptance.hpp), and on a concave field each segment that
// leaves it between the cost model's samples (cutting a reflex corner)
// penalised exactly, as the flight check `inside_area` will find it.
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/geometry/polygon.hpp"
#include "uavplan/optim/problem.hpp"

namespace uavplan::planning {

class PathProblem final : public optim::Problem {
 public:
  PathProblem(const mission::Mission& mission, const cost::CostModel& cost, int waypoints);

  [[nodiscard]] std::size_t dimension() const override { return lower_.size(); }
  [[nodiscard]] const std::vector<double>& lower() const override { return lower_; }
  [[nodiscard]] const std::vector<double>& upper() const override { return upper_; }
  [[nodiscard]] double evaluate(const double* x) const override;
  /// The straight start-goal line, waypoints evenly spaced along it.
  [[nodiscard]] std::vector<double> initial_guess() const override;

  /// The full path W_0..W_{N+1} for a decision vector.
  [[nodiscard]] Path to_path(const double* x) const;
  [[nodiscard]] int waypoints() const { return waypoints_; }

 private:
  [[nodiscard]] double corner_cut_penalty(const Vec3* points, std::size_t count) const;

  const cost::CostModel* cost_;
  Vec3 start_, goal_;
  int waypoints_;
  double acceptance_radius_m_;
  geometry::Polygon concave_area_;  ///< empty unless the field has a reflex corner
  double area_weight_;
  std::vector<double> lower_, upper_;
};

}  // namespace uavplan::planning
