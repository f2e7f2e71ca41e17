#include "uavplan/geodesy/local_frame.hpp"

namespace uavplan::geodesy {

LocalFrame::LocalFrame(double origin_lat_deg, double origin_lon_deg, double ref_alt_m)
    : projection_(origin_lat_deg, origin_lon_deg, ref_alt_m),
      lat0_(origin_lat_deg),
      lon0_(origin_lon_deg),
      ref_alt_m_(ref_alt_m) {}

Vec2 LocalFrame::to_enu(double lat_deg, double lon_deg) const {
  double x = 0, y = 0, z = 0;
  projection_.Forward(lat_deg, lon_deg, ref_alt_m_, x, y, z);
  return {x, y};
}

Geodetic LocalFrame::to_geodetic(const Vec3& enu) const {
  Geodetic g;
  double h = 0;
  projection_.Reverse(enu.x(), enu.y(), 0.0, g.lat_deg, g.lon_deg, h);
  g.alt_amsl_m = enu.z() + ref_alt_m_;
  return g;
}

}  // namespace uavplan::geodesy
