#pragma once
// The comparison baseline: OMPL's RRT* over the area box, scored by the same
// cost model as every other candidate.
#include <cstdint>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/optim/termination.hpp"

namespace uavplan::planning {

/// The OMPL planner: RRT* (the comparator's baseline), or the stronger
/// asymptotically optimal ones of OMPL 1.5 that `bench` also runs.
enum class SamplingPlanner { rrt_star, informed_rrt_star, bit_star };

struct RrtStarOptions {
  SamplingPlanner planner = SamplingPlanner::rrt_star;
  double budget_s = 1.0;  ///< wall-clock budget
  /// Seeds the planner's and the sampler's own RNGs, so one seed repeats in
  /// any process and any number of calls (ompl::RNG::setSeed alone holds
  /// once per process only). At a wall-clock budget, the number of
  /// iterations still varies with the machine; `max_iterations` fixes it.
  std::uint64_t seed = 1;
  std::uint64_t max_iterations = 0;   ///< 0: the budget alone stops the run
  double motion_resolution_m = 0.25;  ///< motion checks at least this fine
  double range_m = 0;                 ///< RRT* extension length; 0 = OMPL's default
};

struct RrtStarResult {
  bool solved = false;         ///< an exact solution (start to goal) was found
  Path path;                   ///< start..goal; empty when not solved
  std::vector<double> speeds;  ///< chosen as for every plan (speed_choice.hpp); empty: the cruise speed
  cost::CostBreakdown cost;
  double time_to_first_solution_s = -1;  ///< -1: none
  double planning_time_s = 0;
};

/// Valid state: the sphere of radius r_safe touches no cylinder and the
/// height above the terrain is inside the altitude band. The path is scored
/// with p_energy = `energy_weight`.
RrtStarResult plan_rrtstar(const mission::Mission& mission, const RrtStarOptions& options, double energy_weight,
                           const optim::Termination& termination = {});

}  // namespace uavplan::planning
