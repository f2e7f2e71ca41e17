#pragma once
// Repair steps after the search (named option `repair_band=1`, the default
// preset's): first, a path that comes inside a tree's safety radius (the
// swarm searched with the planning margin, planning_margin.hpp, and a gap
// narrower than the margin leaves it a few cm off) has the ends of that
// segment pushed out, a few passes at most. Then the band:
// (optimizers.md "Extensions") the cost model samples the altitude band at S points per segment, the
// flight checks every 0.25 m, so a path that hugs z_min over a hill can dip
// a few millimetres below it between two samples. This lifts (or lowers)
// the inner waypoints of each offending segment by the violation plus 1 cm,
// a few passes at most; where that does not settle (on a steep ridge the
// passes chase each other from segment to segment), it starts again from
// the path as it came and puts a waypoint in the middle of the band at each
// segment's worst point instead. A result is kept only when it is better by
// the flight checks and no worse in collision and feasibility.
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/planning/selection.hpp"

namespace uavplan::planning {

/// Only the first step, whatever the params: where the flight (ArduCopter's,
/// where it flies one) enters a tree's r + r_safe or leaves a polygon
/// field, the ends of that segment pushed out, kept when it helps.
ScoredPath repair_clearance(const mission::Mission& mission, const cost::CostModel& cost, ScoredPath best);

/// `best` repaired when the mission's params ask for it and it helps.
ScoredPath repair_for_flight(const mission::Mission& mission, const cost::CostModel& cost, ScoredPath best);

}  // namespace uavplan::planning
