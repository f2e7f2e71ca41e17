#pragma once
// Which island's path is the result: the same rule in one process and in the
// energy estimator, so that both give the same answer.
#include <vector>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/geometry/vec.hpp"

namespace uavplan::planning {

struct ScoredPath {
  int island = 0;
  Path path;
  cost::CostBreakdown cost;
  std::vector<double> speeds;  ///< one per segment; empty: the cruise speed
  int merged_waypoints = 0;    ///< inside the acceptance radius, merged (waypoint_acceptance.hpp)
};

/// An island's best path, flown at the speeds the swarm's objective gave it
/// and scored in full.
ScoredPath score_island_best(const cost::CostModel& cost, int island, Path path);

/// Index of the best: flyable, then feasible, before the rest, then the
/// lowest J_total (+inf last), then the lowest island index. `paths` must
/// not be empty.
std::size_t select_best(const std::vector<ScoredPath>& paths);

/// `s` as the vehicle flies it: waypoints inside the acceptance radius
/// merged, keeping the earlier or the later of a close pair, whichever
/// select_best prefers; `s` itself when nothing is merged.
ScoredPath as_flown(const mission::Mission& mission, const cost::CostModel& cost, const ScoredPath& s);

/// At most this many waypoints drop_needless_waypoints removes from one path.
inline constexpr std::size_t kMaxPrunedWaypoints = 64;

/// `best` without the waypoints it does not need, with the planner option
/// `prune_waypoints` (the default preset): ArduCopter slows at every
/// waypoint (cost-model.md 4f), so a waypoint whose removal lowers J_total
/// while the path stays flyable, and no closer to the trees than it is (or
/// than the planning margin, where it keeps more), goes; one at a time, the
/// cheapest first, until none does. `best` unchanged otherwise.
ScoredPath drop_needless_waypoints(const mission::Mission& mission, const cost::CostModel& cost, ScoredPath best);

/// The result of a plan from its islands' scored bests: each as flown, the best of them,
/// needless waypoints dropped, its band repaired where the mission asks for it (flight_repair.hpp), and
/// its speeds optimised (speed_choice.hpp). The same steps in this process
/// and in the energy estimator, so that both give the same answer.
ScoredPath finish_plan(const mission::Mission& mission, const cost::CostModel& cost,
                       const std::vector<ScoredPath>& islands);

}  // namespace uavplan::planning
