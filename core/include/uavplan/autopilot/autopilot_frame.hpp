#pragma once
// The frame ArduCopter navigates in: metres north and east of its EKF
// origin (home) by its own flat-Earth scaling, one degree of latitude
// 111,318.84 m everywhere and a degree of longitude that times the cosine
// of the mean latitude. The ellipsoid's degree of latitude is up to 0.7 %
// shorter (at the equator), so distances, speeds and times are flown in
// this frame and the flown track is mapped back to the mission's ENU.
#include <optional>

#include "uavplan/geodesy/local_frame.hpp"
#include "uavplan/geometry/vec.hpp"

namespace uavplan::autopilot {

/// ArduPilot's LOCATION_SCALING_FACTOR: metres per degree, on a sphere.
inline constexpr double kMetresPerDegree = 111318.84502145034;

class AutopilotFrame {
 public:
  /// Home: where the vehicle took off (the EKF origin).
  AutopilotFrame(double home_lat_deg, double home_lon_deg);

  /// East, north of a position; the height passes through.
  [[nodiscard]] Vec3 from_geodetic(double lat_deg, double lon_deg, double height) const;
  /// Latitude and longitude of an east, north offset (x: lat, y: lon).
  [[nodiscard]] Vec2 to_geodetic(const Vec3& en) const;

 private:
  double lat0_, lon0_;
};

/// Carries points between a mission's ENU frame and the autopilot's frame
/// about a home given in that ENU frame (heights unchanged).
class FrameMap {
 public:
  /// `mission_frame`: none for a mission without a geodetic origin, whose
  /// ENU is taken as the autopilot's frame (same metres).
  FrameMap(const std::optional<geodesy::LocalFrame>& mission_frame, const Vec3& home_enu);

  [[nodiscard]] Vec3 to_autopilot(const Vec3& enu) const;
  [[nodiscard]] Vec3 to_enu(const Vec3& autopilot) const;

 private:
  std::optional<geodesy::LocalFrame> mission_;
  AutopilotFrame frame_;
  Vec3 home_;
};

}  // namespace uavplan::autopilot
