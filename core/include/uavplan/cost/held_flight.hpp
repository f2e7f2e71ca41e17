#pragma once
// A flight that stops and holds (issue 28): a vehicle file's waypoint
// holds, LOITER_TIME, NAV_DELAY, RTL's loiter, and the waypoints ArduCopter
// does not pass through (before LAND or RTL). ArduCopter's flight
// (cost-model.md 4f) stops and hovers where the file says; the profile of 4c
// (`autopilot: trapezoid`) flies the path in pieces, at rest at each stop,
// and each hold adds hover power times its duration.
#include <vector>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

/// The breakdown of `path` at `speeds` (as CostModel::breakdown), flown
/// with the vehicle at rest at every point where `stop` is true and
/// hovering `hold_s` seconds at each point. Time, energy, J_energy,
/// J_total, the battery and limit checks and flyable follow. Sizes: one
/// per point (stop, hold_s), per segment (speeds, or empty).
[[nodiscard]] CostBreakdown breakdown_with_stops(const mission::Mission& mission, const CostModel& cost,
                                                 const Path& path, const std::vector<double>& speeds,
                                                 const std::vector<bool>& stop, const std::vector<double>& hold_s);

/// The holds ArduCopter's flight of breakdown_with_stops() takes, one per
/// point: each point's hold, a stop without one a hold of a millisecond
/// (the vehicle comes to rest there); the take-off point's hold is hover
/// before the flight (0 here). What its track and every finding on it
/// (CostModel::flown) must be given to be the flight that was scored.
[[nodiscard]] std::vector<double> holds_with_stops(const Path& path, const std::vector<bool>& stop,
                                                   const std::vector<double>& hold_s);

/// Power to hover in the mission's wind (the momentum model at rest, or
/// the paper model's P_hover).
[[nodiscard]] double hover_power_w(const mission::Mission& mission, const EnergyModel& energy);

}  // namespace uavplan::cost
