#include "uavplan/planning/rrtstar.hpp"

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <chrono>
#include <mutex>

#include "uavplan/cost/cost_model.hpp"

namespace uavplan::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// OMPL takes one seed per process, before its first random number.
void seed_ompl_once(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed == 0 ? 1 : seed));
  });
}

Vec3 to_vec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

}  // namespace

RrtStarResult plan_rrtstar(const mission::Mission& mission, const RrtStarOptions& options, double energy_weight,
                           const optim::Termination& termination) {
  seed_ompl_once(options.seed);
  const auto& area = mission.world.area;
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  bounds.setLow(0, 0);
  bounds.setHigh(0, area.width_m);
  bounds.setLow(1, 0);
  bounds.setHigh(1, area.depth_m);
  bounds.setLow(2, 0);
  bounds.setHigh(2, area.height_m);
  space->setBounds(bounds);

  og::SimpleSetup setup(space);
  const auto& si = setup.getSpaceInformation();
  const world::ClearanceChecker clearance(mission.world, mission.vehicle.safety_radius_m);
  const auto& terrain = mission.world.terrain;
  const auto band = mission.band;
  setup.setStateValidityChecker([&](const ob::State* s) {
    const Vec3 p = to_vec(s);
    const double h = p.z() - terrain.height_at(p.x(), p.y());
    return h >= band.min_m && h <= band.max_m && clearance.collision_free({p, p});  // a zero-length capsule: the sphere
  });
  si->setStateValidityCheckingResolution(options.motion_resolution_m / space->getMaximumExtent());

  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < 3; ++i) {
    start[static_cast<unsigned>(i)] = mission.start[i];
    goal[static_cast<unsigned>(i)] = mission.goal[i];
  }
  setup.setStartAndGoalStates(start, goal);
  setup.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  auto planner = std::make_shared<og::RRTstar>(si);
  if (options.range_m > 0) planner->setRange(options.range_m);
  setup.setPlanner(planner);
  setup.setup();

  const auto began = std::chrono::steady_clock::now();
  std::atomic<double> first_solution{-1};
  setup.getProblemDefinition()->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost) {
        if (first_solution.load() < 0)
          first_solution = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      });
  // The budget, or a cancel or deadline of the caller's, whichever comes first.
  const ob::PlannerTerminationCondition stop = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(options.budget_s),
      ob::PlannerTerminationCondition([&] { return termination.check() != optim::StopReason::completed; }));
  const ob::PlannerStatus status = setup.solve(stop);

  RrtStarResult r;
  r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  r.time_to_first_solution_s = first_solution.load();
  r.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!r.solved) return r;
  for (const ob::State* s : setup.getSolutionPath().getStates()) r.path.push_back(to_vec(s));
  if (r.time_to_first_solution_s < 0) r.time_to_first_solution_s = r.planning_time_s;
  const cost::CostModel cost(mission, energy_weight);
  r.cost = cost.breakdown(r.path);
  r.min_clearance_m = cost.clearance().min_clearance_m(r.path);
  return r;
}

}  // namespace uavplan::planning
