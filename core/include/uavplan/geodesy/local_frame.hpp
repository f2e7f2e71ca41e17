#pragma once
// The mission's local ENU frame (cost-model.md, "Frame and path").
#include <GeographicLib/LocalCartesian.hpp>

#include "uavplan/geometry/vec.hpp"

namespace uavplan::geodesy {

struct Geodetic {
  double lat_deg = 0;
  double lon_deg = 0;
  double alt_amsl_m = 0;
};

/// ENU frame whose origin is the area's south-west corner at `ref_alt_m`.
/// Heights in the frame are plain offsets from `ref_alt_m` (z + ref_alt_m =
/// AMSL), so only the horizontal position goes through the ellipsoid.
class LocalFrame {
 public:
  LocalFrame(double origin_lat_deg, double origin_lon_deg, double ref_alt_m);

  [[nodiscard]] Vec2 to_enu(double lat_deg, double lon_deg) const;
  /// The distance from the origin on the ellipsoid (GeographicLib's
  /// geodesic). The tangent plane folds the far side of the Earth onto the
  /// field (a point near the antipode lands near the origin), so every
  /// position from data is checked with this before to_enu.
  [[nodiscard]] double distance_m(double lat_deg, double lon_deg) const;
  [[nodiscard]] Geodetic to_geodetic(const Vec3& enu) const;
  [[nodiscard]] double ref_alt_m() const { return ref_alt_m_; }
  [[nodiscard]] double origin_lat_deg() const { return lat0_; }
  [[nodiscard]] double origin_lon_deg() const { return lon0_; }

 private:
  GeographicLib::LocalCartesian projection_;
  double lat0_;
  double lon0_;
  double ref_alt_m_;
};

}  // namespace uavplan::geodesy
