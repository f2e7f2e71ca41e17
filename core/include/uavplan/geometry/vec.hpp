#pragma once
// Basic geometric types shared by every part of the core library.
#include <Eigen/Core>
#include <vector>

namespace uavplan {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// A path in the local ENU frame: W_0 = start, W_1..W_N, W_{N+1} = goal.
using Path = std::vector<Vec3>;

/// The length of the straight lines through a path's points.
inline double polyline_length(const Path& path) {
  double length = 0;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) length += (path[j + 1] - path[j]).norm();
  return length;
}

}  // namespace uavplan
