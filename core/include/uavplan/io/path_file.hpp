#pragma once
// Reading a path for `uavplan evaluate`: CSV `x,y,z` lines or a result.json.
#include <string>

#include "uavplan/geometry/vec.hpp"

namespace uavplan::io {

/// Throws std::runtime_error naming the file, the line and what is wrong.
Path read_path_file(const std::string& path);

}  // namespace uavplan::io
