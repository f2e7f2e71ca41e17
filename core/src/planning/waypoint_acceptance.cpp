#include "uavplan/planning/waypoint_acceptance.hpp"

#include <algorithm>

namespace uavplan::planning {

std::size_t merge_within_acceptance(Vec3* points, std::size_t count, double radius) {
  if (count < 3 || !(radius > 0)) return count;
  const Vec3 goal = points[count - 1];
  std::size_t kept = 1;
  for (std::size_t i = 1; i + 1 < count; ++i)
    if ((points[i] - points[kept - 1]).norm() >= radius && (goal - points[i]).norm() >= radius)
      points[kept++] = points[i];
  points[kept++] = goal;
  return kept;
}

AcceptedPath merge_within_acceptance(const Path& path, double radius, KeepWaypoint keep) {
  AcceptedPath out{path, 0};
  // The later point of a close pair stays: the same rule on the reversed path.
  if (keep == KeepWaypoint::later) std::reverse(out.path.begin(), out.path.end());
  out.path.resize(merge_within_acceptance(out.path.data(), out.path.size(), radius));
  if (keep == KeepWaypoint::later) std::reverse(out.path.begin(), out.path.end());
  out.merged = static_cast<int>(path.size() - out.path.size());
  return out;
}

}  // namespace uavplan::planning
