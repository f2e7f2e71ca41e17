#include "uavplan/geodesy/local_frame.hpp"

#include <GeographicLib/Geodesic.hpp>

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

double LocalFrame::distance_m(double lat_deg, double lon_deg) const {
  double s12 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(lat0_, lon0_, lat_deg, lon_deg, s12);
  return s12;
}

Geodetic LocalFrame::to_geodetic(const Vec3& enu) const {
  Geodetic g;
  double h = 0;
  projection_.Reverse(enu.x(), enu.y(), 0.0, g.lat_deg, g.lon_deg, h);
  g.alt_amsl_m = enu.z() + ref_alt_m_;
  return g;
}

}  // namespace uavplan::geodesy
