#pragma once
// What a person needs before a path goes to a vehicle: which flight check
// failed and where, in the mission's own frame, and the warnings.
#include <string>
#include <vector>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cli {

/// A failed check of cost-model.md section 7 (or the collision and
/// feasibility behind `flyable`), where it fails worst.
struct CheckFinding {
  std::string check;  ///< collision_free, feasible, above_terrain, within_band, inside_area
  std::string where;  ///< the segment, the position (lat/lon for a geodetic mission) and by how much
};

/// One finding per failed check, its worst place. Empty when flyable.
std::vector<CheckFinding> check_findings(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c);

/// The findings as lines: "within_band: segment 3 at (...) is 6.00 m above z_max ...".
std::vector<std::string> flyability_problems(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c);

/// Warnings that do not stop a flight: a clearance under
/// vehicle.warn_clearance_m.
std::vector<std::string> flight_warnings(const mission::Mission& m, const cost::CostBreakdown& c);
/// The same, and a corner the autopilot would cut into a tree's margin
/// (WPNAV_RADIUS), with the largest radius that keeps clear.
std::vector<std::string> flight_warnings(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c);

}  // namespace uavplan::cli
