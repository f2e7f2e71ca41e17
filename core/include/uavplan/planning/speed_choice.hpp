#pragma once
// The speeds a plan flies (cost-model.md 4e, optimizers.md "Speeds").
//
// How: the swarm moves only the waypoints. Its objective flies each segment
// at the planner's speed for that segment's direction (the speed of least
// energy per metre in cruise, within speed_range_mps and the airspeed
// limit: EnergyModel::planned_speed), so the route is chosen for the
// speeds it will be flown at. The best path's speeds are then optimised on
// the exact profile (corners, ramps, caps) by coordinate descent: a golden
// section per segment, then per pair of neighbours together (a corner's
// speed follows the slower of its two segments, which one alone cannot
// raise), until a sweep gains nothing. Deterministic: no random numbers.
#include <optional>
#include <vector>

#include "uavplan/cost/cost_model.hpp"

namespace uavplan::planning {

/// The speeds the swarm's objective gave `path` (one per segment); empty
/// when the planner chooses none: no speed range, the paper model, or
/// p_energy = 0 (the cruise speed everywhere).
std::vector<double> planned_speeds(const cost::CostModel& cost, const Path& path);

/// The speeds of least energy for `path` in the mission's speed range and
/// airspeed limit, from `start` (planned_speeds when empty). Empty when the
/// planner chooses none.
std::vector<double> optimise_speeds(const cost::CostModel& cost, const Path& path, std::vector<double> start = {});

/// For a plan flown at one fixed speed: the single speed, in (0,
/// airspeed_max] and under its margin, at which `path` would use the least
/// energy, and that energy (momentum model; nullopt for the paper model or a
/// path of no length). What the report says the best speed would save.
struct SingleSpeed {
  double speed_mps = 0;
  double energy_j = 0;
};
std::optional<SingleSpeed> best_single_speed(const cost::EnergyModel& energy, const Path& path);
/// The same on the flight `cost` scores (ArduCopter's, where it flies one:
/// the speed commanded, and the energy of the flight that makes of it, so a
/// speed the vehicle never reaches saves nothing).
std::optional<SingleSpeed> best_single_speed(const cost::CostModel& cost, const Path& path);

}  // namespace uavplan::planning
