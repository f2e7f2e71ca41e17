#pragma once
// Strict loader for mission-file.md: every unknown key and every violated rule
// is an error naming the file, the key path and what was expected.
#include <string>

#include "uavplan/mission/mission.hpp"
#include "uavplan/mission/mission_error.hpp"
#include "uavplan/mission/mission_limits.hpp"

namespace uavplan::mission {

/// Loads and validates a mission file. Throws MissionError; on error nothing
/// is returned, so nothing is half-loaded.
Mission load_mission_file(const std::string& path);

/// Same, from YAML text; `origin` names the source in messages and is the
/// directory base for relative terrain grid paths.
Mission load_mission_text(const std::string& yaml_text, const std::string& origin);

/// The contents of a regular file of at most `max_bytes` (a FIFO, device or
/// larger file is a MissionError naming the path).
std::string read_regular_file(const std::string& path, std::size_t max_bytes);

}  // namespace uavplan::mission
