#pragma once
// What a mission must hold whatever it came from (a mission file, a DDS
// sample, code): every number in its range, the rules that span keys, and
// start and goal inside the area and clear of the obstacles.
#include <string>

#include "uavplan/mission/mission.hpp"
#include "uavplan/mission/mission_error.hpp"

namespace uavplan::mission {

// Each throws MissionError naming the key it refuses (e.g.
// "planner.migration.migrants"), unlocated: the loader adds the file and
// line, a service says "request".

/// A planner section that asks for more islands or swarm memory than one
/// plan may use (limits.hpp).
void check_planner_budget(const PlannerSettings& planner);
/// A world built in code (a DDS sample) with a number outside its range
/// (its buildings and no-fly zones included).
void check_world_limits(const world::World& w);
/// The rest of the mission's numbers (parameters.hpp) and the rules that
/// span keys: the vehicle, wind, weights, band and planner, what a DDS plan
/// request carries.
void check_settings_limits(const Mission& m);
/// Both of the above.
void check_limits(const Mission& m);
/// check_limits, then start and goal inside the area, in its altitude
/// range and clear of the obstacles (ErrorKind start_outside ...
/// goal_occupied).
void check_mission(const Mission& m);
/// check_mission with the error located in `origin` (a file, "request").
void validate_mission(const Mission& m, const std::string& origin);

}  // namespace uavplan::mission
