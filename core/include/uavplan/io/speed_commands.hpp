#pragma once
// The DO_CHANGE_SPEED commands of a vehicle file: the horizontal ground
// speed of each segment (cost-model.md 4e; autopilots command horizontal
// speed: ArduPilot's WPNAV_SPEED and DO_CHANGE_SPEED, PX4's MPC_XY_CRUISE),
// written before the waypoint the segment flies to, wherever it changes.
#include <optional>
#include <vector>

#include "uavplan/geometry/vec.hpp"

namespace uavplan::io {

/// Speeds are written to the centimetre per second.
inline constexpr double kSpeedResolutionMps = 0.01;

/// Per segment j: V_j |d_xy| (rounded down to kSpeedResolutionMps) when it
/// differs from the last one commanded, else nullopt; nullopt too for a
/// segment with no horizontal part (a climb or descent in place flies at the
/// autopilot's vertical limits). `speeds_mps`: V_j after the caps, one per
/// segment (CostBreakdown::speeds_mps).
std::vector<std::optional<double>> speed_commands(const Path& path, const std::vector<double>& speeds_mps);

/// The speeds a vehicle file's commands fly: V_j = h / |d_xy| of the
/// horizontal speed h in force on segment j (`commanded[j]`, nullopt: none
/// yet). Segments with no horizontal part, or no command, get `vertical`
/// or `fallback` respectively: V_j for them is the caller's to choose.
std::vector<double> speeds_from_commands(const Path& path, const std::vector<std::optional<double>>& commanded,
                                         double fallback, double vertical);

}  // namespace uavplan::io
