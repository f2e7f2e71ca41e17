#include "uavplan/planning/rrtstar.hpp"

#include "uavplan/planning/speed_choice.hpp"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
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

// OMPL's global seed holds for RNGs made after it, once per process. It
// fixes the RNGs this file does not reach (GNAT's pivot choice, which does
// not change exact nearest-neighbour answers); the ones that shape the tree
// are seeded per call below.
void configure_ompl_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(1);
  });
}

std::uint_fast32_t local_seed(std::uint64_t seed, std::uint64_t stream) {
  // splitmix64 finaliser: distinct, well-mixed seeds for the two RNGs.
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
  return static_cast<std::uint_fast32_t>((z ^ (z >> 31U)) & 0xffffffffULL);
}

// RRTstar's goal-bias RNG is protected: a subclass seeds it.
class SeededRrtStar : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTstar(si) {
    rng_.setLocalSeed(seed);
  }
};

// The uniform sampler RRT* draws its states from, seeded likewise.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

Vec3 to_vec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

// A motion is valid when its capsule touches no cylinder (exactly, closed form:
// sampling alone lets a segment graze a trunk between two valid samples)
// and its samples, 0.25 m apart or closer, are inside the altitude band.
class CapsuleMotionValidator : public ob::MotionValidator {
 public:
  CapsuleMotionValidator(const ob::SpaceInformationPtr& si, const world::ClearanceChecker& clearance)
      : ob::MotionValidator(si), band_(si), clearance_(clearance) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = capsule_free(s1, s2) && band_.checkMotion(s1, s2);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (!band_.checkMotion(s1, s2, last_valid)) {
      ++invalid_;
      // The band's last valid state may still be past a graze: shorten to the capsule's.
      shorten_to_free_capsule(s1, last_valid);
      return false;
    }
    if (capsule_free(s1, s2)) {
      ++valid_;
      return true;
    }
    ++invalid_;
    last_valid.second = 1.0;
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s2);
    shorten_to_free_capsule(s1, last_valid);
    return false;
  }

 private:
  bool capsule_free(const ob::State* a, const ob::State* b) const {
    return clearance_.collision_free({to_vec(a), to_vec(b)});
  }

  // Bisects for the largest t in [0, last_valid.second] whose capsule from s1 is free.
  void shorten_to_free_capsule(const ob::State* s1, std::pair<ob::State*, double>& last_valid) const {
    if (last_valid.first == nullptr || capsule_free(s1, last_valid.first)) return;
    ob::State* end = si_->cloneState(last_valid.first);
    double lo = 0, hi = last_valid.second;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      si_->getStateSpace()->interpolate(s1, end, mid / last_valid.second, last_valid.first);
      (capsule_free(s1, last_valid.first) ? lo : hi) = mid;
    }
    si_->getStateSpace()->interpolate(s1, end, lo / last_valid.second, last_valid.first);
    last_valid.second = lo;
    si_->freeState(end);
  }

  ob::DiscreteMotionValidator band_;
  const world::ClearanceChecker& clearance_;
};

}  // namespace

RrtStarResult plan_rrtstar(const mission::Mission& mission, const RrtStarOptions& options, double energy_weight,
                           const optim::Termination& termination) {
  configure_ompl_once();
  const auto& area = mission.world.area;
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  bounds.setLow(0, area.x_min_m);
  bounds.setHigh(0, area.x_max_m);
  bounds.setLow(1, area.y_min_m);
  bounds.setHigh(1, area.y_max_m);
  bounds.setLow(2, 0);
  bounds.setHigh(2, area.height_m);
  space->setBounds(bounds);
  space->setStateSamplerAllocator([seed = local_seed(options.seed, 1)](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, seed);
  });

  og::SimpleSetup setup(space);
  const auto& si = setup.getSpaceInformation();
  const world::ClearanceChecker clearance(mission.world, mission.vehicle.safety_radius_m);
  const auto& terrain = mission.world.terrain;
  const auto band = mission.band;
  setup.setStateValidityChecker([&](const ob::State* s) {
    const Vec3 p = to_vec(s);
    const double h = p.z() - terrain.height_at(p.x(), p.y());
    return h >= band.min_m && h <= band.max_m && area.contains_xy(p.x(), p.y()) &&
           clearance.collision_free({p, p});  // a zero-length capsule: the sphere
  });
  si->setStateValidityCheckingResolution(options.motion_resolution_m / space->getMaximumExtent());
  si->setMotionValidator(std::make_shared<CapsuleMotionValidator>(si, clearance));

  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < 3; ++i) {
    start[static_cast<unsigned>(i)] = mission.start[i];
    goal[static_cast<unsigned>(i)] = mission.goal[i];
  }
  setup.setStartAndGoalStates(start, goal);
  setup.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  if (options.planner == SamplingPlanner::rrt_star) {
    auto planner = std::make_shared<SeededRrtStar>(si, local_seed(options.seed, 0));
    if (options.range_m > 0) planner->setRange(options.range_m);
    setup.setPlanner(planner);
  } else if (options.planner == SamplingPlanner::informed_rrt_star) {
    // (Its own RNG is not seeded per call: runs repeat only per process.)
    auto planner = std::make_shared<og::InformedRRTstar>(si);
    if (options.range_m > 0) planner->setRange(options.range_m);
    setup.setPlanner(planner);
  } else {
    // Its default is the k-nearest variant, which OMPL 1.5 renames (with a
    // warning per run) unless it is given that name.
    setup.setPlanner(std::make_shared<og::BITstar>(si, "kBITstar"));
  }
  setup.setup();

  const auto began = std::chrono::steady_clock::now();
  std::atomic<double> first_solution{-1};
  setup.getProblemDefinition()->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost) {
        if (first_solution.load() < 0)
          first_solution = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      });
  // The budget, an iteration cap, or a cancel or deadline of the caller's,
  // whichever comes first. RRT* asks once per iteration.
  std::uint64_t asked = 0;
  const ob::PlannerTerminationCondition stop = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(options.budget_s), ob::PlannerTerminationCondition([&] {
        return (options.max_iterations > 0 && ++asked > options.max_iterations) ||
               termination.check() != optim::StopReason::completed;
      }));
  const ob::PlannerStatus status = setup.solve(stop);

  RrtStarResult r;
  r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  r.time_to_first_solution_s = first_solution.load();
  r.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!r.solved) return r;
  for (const ob::State* s : setup.getSolutionPath().getStates()) r.path.push_back(to_vec(s));
  if (r.time_to_first_solution_s < 0) r.time_to_first_solution_s = r.planning_time_s;
  // Its speeds chosen as for the swarms' paths, so that the comparison
  // differs in the planner only.
  const cost::CostModel cost(mission, energy_weight);
  r.speeds = optimise_speeds(cost, r.path);
  r.cost = cost.breakdown(r.path, r.speeds);
  return r;
}

}  // namespace uavplan::planning
