#pragma once
// The physical range of every number a mission may hold: the mission loader,
// the DDS services and `evaluate` all check against these, so no input can
// overflow a sample count, exhaust memory or reach a library assertion.
#include <cstddef>

namespace uavplan::mission::limits {

inline constexpr double kMaxAreaExtentM = 50'000;   ///< width, depth: 50 km
inline constexpr double kMaxHeightM = 10'000;       ///< H_max, obstacle heights, band
inline constexpr double kMaxCoordinateM = 100'000;  ///< |x|, |y| of anything in the frame
/// Geodetic positions: at most this far from the frame's origin on the ellipsoid
/// (the corner of a 100 km square), checked before they enter the frame.
inline constexpr double kMaxGeodeticDistanceM = 141'422;
inline constexpr double kMinElevationM = -1'000;  ///< terrain and ref_alt_m, AMSL
inline constexpr double kMaxElevationM = 10'000;
inline constexpr double kMaxObstacleRadiusM = 1'000;
inline constexpr double kMaxSeverity = 1e6;
inline constexpr double kMaxSafetyRadiusM = 100;
inline constexpr double kMinSpeedMps = 0.1, kMaxSpeedMps = 50;
inline constexpr double kMinDtS = 1e-3, kMaxDtS = 10;
inline constexpr double kMaxPowerW = 1e6;            ///< p_hover_w
inline constexpr double kMaxPowerCoefficient = 1e6;  ///< alpha, beta
inline constexpr double kMaxBatteryJ = 1e12;
// The momentum model's vehicle (cost-model.md 4c) and its limits (4e, 7).
/// g, as cost-model.md fixes it: thrust against it, and a_max stays below it.
inline constexpr double kGravityMps2 = 9.81;
inline constexpr double kMinAccelMps2 = 1e-3;   ///< a_max; below g by the spec
inline constexpr double kMinRateMps = 0.01;     ///< climb_max, descent_max
inline constexpr double kMaxAirspeedMps = 100;  ///< airspeed_max, wind
inline constexpr double kMaxMassKg = 1'000;
inline constexpr int kMaxRotors = 64;
inline constexpr double kMaxRotorRadiusM = 10;
inline constexpr double kMaxDragAreaM2 = 100;
inline constexpr double kMaxTipSpeedMps = 1'000;
inline constexpr double kMaxInducedFactor = 100;
inline constexpr double kMaxAirDensity = 10;       ///< kg/m^3
inline constexpr double kMinPhysicalValue = 1e-3;  ///< the least a "positive" mass, radius, tip speed or density may be
inline constexpr double kMaxWeight = 1e9;
inline constexpr double kMaxDeadlineS = 86'400;  ///< a day
inline constexpr std::size_t kMaxObstacles = 100'000;
inline constexpr std::size_t kMaxPolygonVertices = 1'024;
inline constexpr std::size_t kMaxVisitPoints = 200;         ///< visit.points (mission-file.md)
inline constexpr std::size_t kMaxNoFlyZones = 1'000;        ///< no_fly polygons
inline constexpr std::size_t kMaxTerrainCells = 4'194'304;  ///< a DEM is resampled to at most this many
inline constexpr std::size_t kMaxMissionFileBytes = 64u << 20;
inline constexpr std::size_t kMaxPathPoints = 1'000'000;  ///< a path read from a file or from DDS
inline constexpr std::size_t kMaxFlownPoints = 100'000;   ///< points a vehicle file flies, DO_JUMP loops unrolled
inline constexpr double kMaxScoredPathM = 10'000'000;     ///< a path `evaluate` scores: 10,000 km, far past any battery
inline constexpr double kMaxEnergySamples = 1e8;          ///< the paper model's samples of one path
inline constexpr std::size_t kMaxGeodataTextBytes = 64u << 20;    ///< CSV, GeoJSON, KML, ESRI grid: parsed whole
inline constexpr std::size_t kMaxGeodataFileBytes = 1024u << 20;  ///< GeoPackage, GeoTIFF, .hgt: read in blocks
inline constexpr double kMaxGeodataReadS = 60;                    ///< one geodata file read, end to end
inline constexpr std::size_t kMaxDemWindowCells = 16u << 20;      ///< cells of a DEM read at once (128 MB)
inline constexpr std::size_t kMaxYamlNodes = 1'000'000;  ///< values in one mission file (about 90,000 inline trees)
inline constexpr std::size_t kMaxJsonDepth = 64;         ///< nesting in result.json or a .plan
inline constexpr std::size_t kMaxJsonNodes = 6'000'000;  ///< values in one JSON file (10^6 points and more)
/// Inner waypoints of a plan (planner.waypoints, and `auto`'s most).
/// ArduCopter keeps a mission in 15-byte items: about 700 on a board's
/// common 16 kB storage (AP_Mission, without an SD card), so 500 leave room
/// for home, takeoff, land and the speed commands between them.
inline constexpr int kMaxWaypoints = 500;
/// What the swarms of one plan may allocate: islands x particles x
/// dimension x 8 bytes x (position, velocity, personal best and spare).
inline constexpr double kMaxSwarmBytes = 2.0 * (1u << 30);
/// Islands (threads) one planner-pool member runs per request.
inline constexpr int kMaxIslandsPerMember = 64;
/// Texts that cross DDS in a bounded string (static_asserted against the IDL).
inline constexpr std::size_t kMaxNameBytes = 128;       ///< the mission's name
inline constexpr std::size_t kMaxObstacleIdBytes = 64;  ///< an obstacle's id

/// The swarm memory a planner section asks for, in bytes.
inline double swarm_bytes(int islands, int particles, int waypoints) {
  return static_cast<double>(islands) * particles * (3.0 * waypoints) * 8.0 * 5.0;
}

/// The most waypoints a swarm of `islands` x `particles` may have: within
/// kMaxSwarmBytes and kMaxWaypoints (0 when not even one fits).
inline int max_waypoints(int islands, int particles) {
  const double per_waypoint = swarm_bytes(islands, particles, 1);
  const double fit = per_waypoint > 0 ? kMaxSwarmBytes / per_waypoint : kMaxWaypoints;
  return fit >= kMaxWaypoints ? kMaxWaypoints : static_cast<int>(fit);
}

}  // namespace uavplan::mission::limits
