#pragma once
// Strict loader for mission-file.md: every unknown key and every violated rule
// is an error naming the file, the key path and what was expected.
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

}  // namespace uavplan::mission
