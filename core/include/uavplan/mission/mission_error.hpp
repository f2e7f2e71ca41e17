#pragma once
// The error of every mission reader and check in core.
#include <stdexcept>

namespace uavplan::mission {

class MissionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace uavplan::mission
