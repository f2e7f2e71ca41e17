#pragma once
// The flight checks of cost-model.md section 7: what a vehicle may be given.
// They are reported, never cost terms; each failed one says where it failed.
#include <limits>
#include <string>
#include <vector>

#include "uavplan/geometry/vec.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

/// Spacing of the altitude samples along every segment.
inline constexpr double kFlightCheckSpacingM = 0.25;

/// Where a check fails worst (the largest by_m over every sample).
struct FlightViolation {
  std::string check;          ///< above_terrain, within_band, inside_area, collision_free
  std::size_t segment = 0;    ///< j of W_j -> W_{j+1}
  Vec3 where = Vec3::Zero();  ///< ENU position
  double by_m = 0;            ///< how far past the limit
  std::string detail;         ///< e.g. "2.1 m below z_min", "inside tree-07"
};

struct FlightChecks {
  bool above_terrain = true;
  bool within_band = true;
  bool inside_area = true;
  std::vector<FlightViolation> violations;                        ///< at most one per check, its worst; by segment
  double lowest_agl_m = std::numeric_limits<double>::infinity();  ///< of every sample: height above the terrain
  double highest_agl_m = -std::numeric_limits<double>::infinity();
};

/// Samples every segment every 0.25 m (both ends) for the height checks and
/// tests each segment against the area exactly.
[[nodiscard]] FlightChecks check_flight(const world::Area& area, const world::Terrain& terrain,
                                        const mission::AltitudeBand& band, const Path& path);
[[nodiscard]] inline FlightChecks check_flight(const mission::Mission& mission, const Path& path) {
  return check_flight(mission.world.area, mission.world.terrain, mission.band, path);
}

}  // namespace uavplan::cost
