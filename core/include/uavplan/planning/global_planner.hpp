#pragma once
// A planner of whole missions, chosen by name per request (Nav2's
// GlobalPlanner): the swarms of the optimiser registry and OMPL's sampling
// planners implement it. plan_mission (planner.hpp) picks one by the
// mission's planner.algorithm.
#include <memory>
#include <string>

#include "uavplan/planning/planner.hpp"

namespace uavplan::planning {

class GlobalPlanner {
 public:
  virtual ~GlobalPlanner() = default;
  /// Plans `mission` until done or `termination` stops it. Throws
  /// NoRouteError when no path can exist, std::invalid_argument on bad
  /// options.
  [[nodiscard]] virtual PlanResult plan(const mission::Mission& mission, const PlanOptions& options,
                                        const optim::Termination& termination,
                                        const optim::ProgressFn& progress) const = 0;
};

/// The planner `algorithm` names: a registered swarm (islands in this
/// process, the planning margin's fallback included: swarm_plan.hpp) or one
/// of OMPL's (rrtstar, informed-rrtstar, bitstar). Throws
/// std::invalid_argument for any other name.
std::unique_ptr<GlobalPlanner> make_planner(const std::string& algorithm);

}  // namespace uavplan::planning
