// A path that arrives from another process is scored again where it lands:
// the sender's verdict is a claim, this process's cost model against its own
// mission is the answer (rule 4). Knows nothing of how the path travelled.
#pragma once

#include <optional>
#include <string>

#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/planner.hpp"

namespace uavplan::planning {

/// What re-checking a landed path found.
struct LandingCheck {
  bool claimed_flyable = false;  ///< what the sender said
  bool flyable = false;          ///< what this process says
  /// The path was scored as sent (scorable, its ends in place, its speeds
  /// flyable): `flyable` false then means one of the flight checks fails.
  bool scored_as_sent = false;
  /// Why the two differ, or why the path cannot be scored at all; empty
  /// when the sender's verdict holds.
  std::string disagreement;
};

/// How close a landed path's ends must be to the mission's start and goal:
/// a path planned for this mission has them exactly, to rounding.
inline constexpr double kLandedEndToleranceM = 1e-6;

/// Why `path` does not start at the mission's start and end at its goal
/// to within `tolerance_m`: the gap and both positions (lat/lon on a
/// geodetic mission); nullopt when it does. The landing check and
/// `evaluate` (which allows a GCS file's rounding) share it.
std::optional<std::string> misplaced_ends(const mission::Mission& mission, const Path& path, double tolerance_m);

/// Replaces `result.cost` (and the speeds, when they cannot be flown as
/// sent) with this process's own breakdown of `result.path` against
/// `mission`, scored energy-ignored when `result.energy_ignored`. A path
/// must start at the mission's start and end at its goal; one that cannot
/// be scored (too short, not finite, too long) is marked not flyable.
LandingCheck recheck_landed(const mission::Mission& mission, PlanResult& result);

}  // namespace uavplan::planning
