#pragma once
// The error of every mission reader and check in core: an Error that also
// names the mission-file key it is about, so that the loader can add the
// line of that key and a service can say which value it refused.
#include <string>

#include "uavplan/error.hpp"

namespace uavplan::mission {

class MissionError : public Error {
 public:
  /// A whole message, about no one key (a file that cannot be read, YAML
  /// that does not parse).
  explicit MissionError(const std::string& what, ErrorKind kind = ErrorKind::invalid_input)
      : Error(kind, what), problem_(what) {}
  /// About `key` ("planner.migration.migrants", "start"): "key: problem".
  MissionError(ErrorKind kind, std::string key, std::string problem)
      : Error(kind, key.empty() ? problem : key + ": " + problem), key_(std::move(key)), problem_(std::move(problem)) {}

  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }
  /// The same error, said to be in `where` ("mission.yaml:12", "request"):
  /// "where: key: problem".
  [[nodiscard]] MissionError located(const std::string& where) const {
    return MissionError(kind(), key_, problem_, where + ": " + what());
  }

 private:
  MissionError(ErrorKind kind, std::string key, std::string problem, const std::string& what)
      : Error(kind, what), key_(std::move(key)), problem_(std::move(problem)) {}

  std::string key_;
  std::string problem_;
};

}  // namespace uavplan::mission
