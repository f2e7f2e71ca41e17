#pragma once
// What a mission must hold whatever it came from (a mission file, a DDS
// sample, code): every number in its range, the rules that span keys, and
// start and goal inside the area and clear of the obstacles.
#include <optional>
#include <string>

#include "uavplan/mission/mission.hpp"
#include "uavplan/mission/mission_error.hpp"

namespace uavplan::mission {

/// Checks the rules that involve the whole mission (start and goal inside
/// the area, above the terrain, clear of obstacles) and limits_problem;
/// throws MissionError. load_* call it; it is public so that a mission
/// built in code can be checked the same way.
void validate_mission(const Mission& m, const std::string& origin);

/// Why a planner section asks for more islands or swarm memory than one
/// plan may use (limits.hpp); nullopt when it fits.
std::optional<std::string> planner_budget_problem(const PlannerSettings& planner);

/// Why a mission (or a world) built in code, e.g. from a DDS sample, holds
/// a number outside its range (parameters.hpp, limits.hpp) or breaks a rule
/// that spans keys; nullopt when none.
std::optional<std::string> limits_problem(const Mission& m);
std::optional<std::string> world_limits_problem(const world::World& w);
/// limits_problem without the world: the vehicle, wind, weights, band and
/// planner (what a DDS plan request carries).
std::optional<std::string> settings_limits_problem(const Mission& m);

}  // namespace uavplan::mission
