#pragma once
// Strict loader for mission-file.md: every unknown key and every violated rule
// is an error naming the file, the key path and what was expected.
#include <optional>
#include <stdexcept>
#include <string>

#include "uavplan/mission/mission.hpp"

namespace uavplan::mission {

class MissionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads and validates a mission file. Throws MissionError; on error nothing
/// is returned, so nothing is half-loaded.
Mission load_mission_file(const std::string& path);

/// Same, from YAML text; `origin` names the source in messages and is the
/// directory base for relative terrain grid paths.
Mission load_mission_text(const std::string& yaml_text, const std::string& origin);

/// Checks the rules that involve the whole mission (start and goal inside
/// the area, above the terrain, clear of obstacles). load_* call it; it is
/// public so that a mission built in code can be checked the same way.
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

/// A position as the user wrote it: lat/lon and height above the terrain
/// for a geodetic mission, ENU x, y, z otherwise.
std::string describe_position(const Mission& m, const Vec3& p);

/// The contents of a regular file of at most `max_bytes` (a FIFO, device or
/// larger file is a MissionError naming the path).
std::string read_regular_file(const std::string& path, std::size_t max_bytes);

}  // namespace uavplan::mission
