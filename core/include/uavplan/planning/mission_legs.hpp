#pragma once
// A mission of several legs (mission-file.md, "Missions of several legs"):
// visit points between start and goal, in the order given or the one of
// least total J, each leg planned as a mission of its own (plan_mission:
// the same cost, checks and gate), split into sorties from the start and
// back when one battery does not suffice. Each sortie is then checked
// whole, as ArduCopter flies its file (holds at the points, the end).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/optim/termination.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/tour_order.hpp"

namespace uavplan::planning {

/// Whether the mission has more than one leg (visit points).
[[nodiscard]] inline bool has_legs(const mission::Mission& m) { return !m.visits.points.empty(); }

/// The nodes of the tour: 0 the start, 1..n the visit points, n + 1 the goal.
[[nodiscard]] std::vector<Vec3> tour_nodes(const mission::Mission& m);
/// A node's name in messages and outputs: "start", a visit point's id, "goal".
[[nodiscard]] std::string node_name(const mission::Mission& m, std::size_t node);

/// m: a visit point counts as reached when the flown track passes this
/// close (issue 30: every visit point a waypoint the vehicle reaches).
inline constexpr double kVisitReachM = 0.5;
/// Each visit point's distance to the nearest point of `path` (a file's
/// waypoints): what a hand-edited file still visits.
[[nodiscard]] std::vector<double> visit_waypoint_gaps_m(const mission::Mission& m, const Path& path);

/// The mission of one leg: `m` from `from` to `to`, no visits.
[[nodiscard]] mission::Mission leg_mission(const mission::Mission& m, const Vec3& from, const Vec3& to);

/// A leg's cost as the order is chosen: J (the legs' J summed is what
/// `order: best` minimises) and energy (for the sorties).
struct LegEstimate {
  double J = 0;
  double energy_J = 0;
};
/// Every leg's estimate from the reference routes (their length and the
/// energy of flying them; +inf where no route exists). Up to
/// kRoutedOrderMaxPoints points every pair is routed; beyond, the pairs are
/// estimated from their straight distance at the routed pairs' J per metre.
inline constexpr std::size_t kRoutedOrderMaxPoints = 30;
[[nodiscard]] std::vector<std::vector<LegEstimate>> estimate_legs(const mission::Mission& m, double energy_weight);

struct LegPlan {
  std::size_t from = 0, to = 0;  ///< tour nodes
  PlanResult result;
};

struct Sortie {
  std::vector<std::size_t> legs;  ///< indices into MissionPlan::legs, in flying order
  Path path;                      ///< the legs joined: the file's waypoints
  std::vector<double> speeds;     ///< per segment
  std::vector<double> holds_s;    ///< per point: the visit points' hold
  std::vector<bool> stops;        ///< per point: the vehicle at rest there
  bool returns_to_start = false;  ///< ends where it began (RTL)
  /// The whole flight, as ArduCopter flies the file (cost::breakdown_with_stops).
  cost::CostBreakdown flight;
  /// Per visit point of the sortie: how far the flown track passes from it.
  std::vector<double> visit_miss_m;
};

struct MissionPlan {
  TourOrder order;  ///< the visit nodes, in flying order; cost: the estimates'
  std::vector<LegPlan> legs;
  std::vector<Sortie> sorties;
  double J_total = 0;  ///< the legs' J summed, each as planned (what the order minimises)
  double J_flown = 0;  ///< the sorties' J summed, each its file's flight (holds and stops included)
  double length_m = 0, energy_J = 0, flight_time_s = 0;
  std::size_t evaluations = 0;
  double wall_time_s = 0;
  bool flyable = false;  ///< every sortie's flight flyable
};

/// One leg to plan: tour nodes `from` -> `to`, its mission (leg_mission),
/// and its number in the order the legs were asked for (0, 1, ...).
struct LegRequest {
  std::size_t from = 0, to = 0;
  std::size_t index = 0;
  std::string name;  ///< "start -> tree-05", for messages
  mission::Mission mission;
};
/// Plans a batch of legs and gives their results in the same order. The
/// order, the sorties and the checks do not depend on where the legs are
/// planned: in this process one after another (plan_legs_here), or through
/// the planner pool, all at once (the GCS client's fan-out).
using LegBatchFn = std::function<std::vector<PlanResult>(const std::vector<LegRequest>&)>;

/// `progress(leg, legs, t, best)`: leg `leg` (LegRequest::index) of about `legs`.
using LegProgressFn = std::function<void(std::size_t, std::size_t, int, double)>;
/// Legs planned in this process, each with the mission's deadline of its own
/// (`termination`'s cancel stops them all); `expected`: the legs the tour has.
[[nodiscard]] LegBatchFn plan_legs_here(const PlanOptions& options, const optim::Termination& termination,
                                        const LegProgressFn& progress, std::size_t expected);

/// Plans the mission's legs with `batch`: first every leg of the order the
/// estimates choose, at once; then, for `order: best`, the legs of the order
/// the planned costs choose; then the ways home of the sorties.
[[nodiscard]] MissionPlan plan_legs(const mission::Mission& m, const PlanOptions& options, const LegBatchFn& batch);
/// plan_legs with the legs planned in this process (plan_legs_here).
[[nodiscard]] MissionPlan plan_legs(const mission::Mission& m, const PlanOptions& options,
                                    const optim::Termination& termination, const LegProgressFn& progress = {});

}  // namespace uavplan::planning
