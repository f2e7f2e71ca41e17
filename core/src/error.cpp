#include "uavplan/error.hpp"

namespace uavplan {

const char* to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::invalid_input:
      return "invalid_input";
    case ErrorKind::start_outside:
      return "start_outside";
    case ErrorKind::goal_outside:
      return "goal_outside";
    case ErrorKind::start_occupied:
      return "start_occupied";
    case ErrorKind::goal_occupied:
      return "goal_occupied";
    case ErrorKind::invalid_planner:
      return "invalid_planner";
    case ErrorKind::no_route:
      return "no_route";
  }
  return "unknown";
}

}  // namespace uavplan
