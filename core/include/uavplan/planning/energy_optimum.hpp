#pragma once
// A reference for the energy (issue 16): the least energy to fly a mission
// on flat terrain in uniform wind, with the momentum model.
//
// In cruise at the best speed for its direction, a metre costs e(psi) =
// min_V P(V d, 0) / V over the mission's speeds (the speed range, or the
// cruise speed alone), which depends only on the direction. The route of
// least cruise energy is then a shortest path under a direction-dependent
// metric around the obstacles (r + r_safe): found on a dense graph whose
// nodes are the start, the goal and K points on a polygon circumscribing
// each circle (its edges are tangent to the circle, so every edge of the
// graph is clear), edges between the pairs that see each other inside the
// area. As K grows the graph's optimum falls to the continuous one; the
// route found is then flown with its speeds optimised (speed_choice.hpp),
// ramps and corners included.
#include <optional>
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::planning {

struct EnergyOptimumStep {
  int points_per_circle = 0;   ///< K
  double cruise_energy_j = 0;  ///< the graph's least integral of e(psi) ds: cruise only, no ramps
  double flown_energy_j = 0;   ///< its route flown with optimised speeds, ramps and corners included
  double length_m = 0;
  Path path;
  std::vector<double> speeds;
};

struct EnergyOptimum {
  std::vector<EnergyOptimumStep> steps;  ///< K = 8, 16, ...: how it converges
  /// The best flown energy of all steps, and its route: the reference.
  [[nodiscard]] const EnergyOptimumStep& best() const;
};

/// nullopt when it does not apply (the paper model, terrain that is not
/// flat, start and goal at different heights above it, buildings) or no
/// route exists.
/// Bounded: K doubles from 8 while K x obstacles stays under `max_nodes`.
std::optional<EnergyOptimum> energy_optimum(const mission::Mission& mission, int max_points_per_circle = 128,
                                            std::size_t max_nodes = 4000);

}  // namespace uavplan::planning
