#pragma once
// The one error shape of core: an exception that says what kind of error it
// is, so that a service maps it to its error code in one place (as Nav2's
// planner server does) and a CLI to its exit code, without reading the text.
// Questions that may have a "why not" answer (no_route_reason,
// simple_polygon_problem, misplaced_ends) return std::optional<std::string>:
// an answer, not an error.
#include <stdexcept>
#include <string>

namespace uavplan {

enum class ErrorKind {
  invalid_input,    ///< a value, key or file the mission file does not allow (DDS: INVALID_REQUEST)
  start_outside,    ///< the start is outside the area or its altitude range (START_OUTSIDE_MAP)
  goal_outside,     ///< (GOAL_OUTSIDE_MAP)
  start_occupied,   ///< the start is inside an obstacle or on the terrain (START_OCCUPIED)
  goal_occupied,    ///< (GOAL_OCCUPIED)
  invalid_planner,  ///< an unknown algorithm, preset or option (INVALID_PLANNER)
  no_route,         ///< the obstacles and the area's edge separate start and goal (NO_VALID_PATH)
};

/// "invalid_input", "start_outside", ...
const char* to_string(ErrorKind kind);

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  [[nodiscard]] ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace uavplan
