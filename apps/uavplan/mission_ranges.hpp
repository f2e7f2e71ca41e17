#pragma once
// The CLI's options that override a mission key take that key's range from
// the parameter table (mission/parameters.hpp): the same numbers as the
// mission file and the DDS check.
#include <CLI/CLI.hpp>

#include <string_view>

#include "uavplan/mission/parameters.hpp"

namespace uavplan::cli {

/// CLI::Range of the mission key `key`, as T (the option's own type, so
/// that --help says INT, not FLOAT). A word the key takes (planner.waypoints:
/// auto) is its number on the command line (0).
template <class T>
CLI::Range mission_range(std::string_view key) {
  const auto& p = mission::parameter(key);
  const double lo = p.word.empty() ? p.range.lo : std::min(p.range.lo, p.word_value);
  return CLI::Range(static_cast<T>(lo), static_cast<T>(p.range.hi));
}

}  // namespace uavplan::cli
