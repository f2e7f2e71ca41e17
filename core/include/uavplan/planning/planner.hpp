#pragma once
// Planning a mission in this process: what `uavplan plan` runs, and what each
// planner-pool member runs for its share of islands.
#include <optional>
#include <stdexcept>
#include <string>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/error.hpp"
#include "uavplan/island/archipelago.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/reference_routes.hpp"

namespace uavplan::planning {

struct PlanOptions {
  bool energy_ignored = false;  ///< p_energy = 0 (E_total still reported)
};

struct PlanResult {
  std::string algorithm;
  std::uint64_t seed = 1;
  int islands = 1;
  int best_island = 0;
  bool energy_ignored = false;
  Path path;                    ///< W_0..W_{N+1}
  std::vector<double> speeds;   ///< commanded speed per segment (cost-model.md 4e); empty: the cruise speed
  int merged_waypoints = 0;     ///< dropped inside the acceptance radius (waypoint_acceptance.hpp)
  bool margin_dropped = false;  ///< planned again at the hard radius: the margin left no flyable path
  cost::CostBreakdown cost;
  std::vector<double> convergence;
  std::size_t evaluations = 0;
  double wall_time_s = 0;
  double migration_wait_ms_per_epoch = 0;  ///< mean time an island waited for migrants
  double time_to_first_solution_s = -1;    ///< RRT* only; -1 otherwise
  optim::StopReason stop = optim::StopReason::completed;
  /// Through the pool, when not every island assigned answered (a member
  /// went silent): the islands the result is from. Empty otherwise.
  std::vector<int> islands_answered;
};

/// The swarm settings and migration policy a mission's planner section asks
/// for: the same in this process and in every pool member.
optim::SwarmSettings swarm_settings(const mission::PlannerSettings& planner);
/// The same, with the reference routes as seeds when the planner's params
/// ask for them (`seed_routes` > 0: that share of the particles, spread by
/// `seed_jitter_m`, default 0.3 m). The same in this process and in every
/// pool member, so results over DDS equal in-process planning.
/// `routes`: the mission's reference routes when the caller has them
/// already (nullptr: computed here if the options ask for seeds).
optim::SwarmSettings swarm_settings(const mission::Mission& mission, int waypoints,
                                    const std::vector<ReferenceRoute>* routes = nullptr);

/// N for the mission: planner.waypoints, or with `waypoints: auto` (0) the
/// corners of the shortest reference route (10 when there is none).
int resolved_waypoints(const mission::Mission& mission, const std::vector<ReferenceRoute>* routes = nullptr);

/// The reference routes the swarm is seeded from: those that keep the
/// planning margin (planning_margin.hpp) where there are any, else those
/// of the real world. The same in this process and in every pool member.
std::vector<ReferenceRoute> seeding_routes(const mission::Mission& mission);

/// Whether planning the mission needs its reference routes (auto
/// waypoints, or seeds).
bool needs_routes(const mission::Mission& mission);

/// Thrown by plan_mission when the reference routes show that no path can
/// exist (the message says why).
class NoRouteError : public Error {
 public:
  explicit NoRouteError(const std::string& why) : Error(ErrorKind::no_route, why) {}
};

island::MigrationPolicy migration_policy(const mission::PlannerSettings& planner);

/// The planners that are not swarms: chosen by name like the registry's.
inline constexpr const char* kRrtStar = "rrtstar";
inline constexpr const char* kInformedRrtStar = "informed-rrtstar";
inline constexpr const char* kBitStar = "bitstar";
/// rrtstar, informed-rrtstar or bitstar: OMPL's sampling planners.
bool is_sampling_planner(const std::string& algorithm);

/// `mission` with the planning margin off (planner option margin = 0).
mission::Mission without_margin(const mission::Mission& mission);

/// Plans with the planner planner.algorithm names (global_planner.hpp). A
/// swarm plan that is not flyable with the planning margin, or that the
/// margin led round a detour, is planned again at the hard radius, in what
/// is left of the deadline, and the better of the two returned
/// (swarm_plan.hpp; `margin_dropped` says when it is the second). Unknown
/// algorithm names, bad params: std::invalid_argument. "rrtstar" runs OMPL's
/// RRT* for `params.budget_s` seconds (default 1).
PlanResult plan_mission(const mission::Mission& mission, const PlanOptions& options,
                        const optim::Termination& termination, const optim::ProgressFn& progress = {});

}  // namespace uavplan::planning
