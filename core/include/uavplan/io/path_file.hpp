#pragma once
// Reading a path for `uavplan evaluate`: CSV `x,y,z[,speed]` lines or a
// result.json (cost-model.md 4e: given speeds).
#include <string>
#include <vector>

#include "uavplan/geometry/vec.hpp"

namespace uavplan::io {

struct PathWithSpeeds {
  Path path;
  std::vector<double> speeds;                ///< one per segment; empty: flown at the cruise speed
  bool speeds_from_momentum_result = false;  ///< a result.json of the momentum model gave them
};

/// CSV: a fourth column on every row but the goal's is segment j's speed
/// (none on any row: the cruise speed); a first row that is exactly
/// x,y,z or x,y,z,speed (any case, spaces allowed; speed_mps too) is a
/// header and skipped. result.json: waypoints_enu, and its
/// speeds_mps when its energy_model is momentum. Speeds are positive and
/// finite (a zero-length segment's is ignored, 0 allowed). Throws
/// std::runtime_error naming the file, the line and what is wrong.
PathWithSpeeds read_path_with_speeds(const std::string& file);
/// The same for `text`, already read from `file` (a regular file, by the
/// caller's bounded read): the file is not opened again.
PathWithSpeeds parse_path_with_speeds(const std::string& file, const std::string& text);
/// The path alone.
Path read_path_file(const std::string& file);

}  // namespace uavplan::io
