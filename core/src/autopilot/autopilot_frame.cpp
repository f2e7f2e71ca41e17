#include "uavplan/autopilot/autopilot_frame.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace uavplan::autopilot {

namespace {
double longitude_scale(double lat_deg) {
  return std::max(std::cos(lat_deg * std::numbers::pi / 180), 0.01);  // ArduPilot's floor near the poles
}
}  // namespace

AutopilotFrame::AutopilotFrame(double home_lat_deg, double home_lon_deg) : lat0_(home_lat_deg), lon0_(home_lon_deg) {}

Vec3 AutopilotFrame::from_geodetic(double lat_deg, double lon_deg, double height) const {
  double dlon = lon_deg - lon0_;
  if (dlon > 180) dlon -= 360;
  if (dlon < -180) dlon += 360;
  return {dlon * kMetresPerDegree * longitude_scale(0.5 * (lat_deg + lat0_)), (lat_deg - lat0_) * kMetresPerDegree,
          height};
}

Vec2 AutopilotFrame::to_geodetic(const Vec3& en) const {
  const double lat = lat0_ + en.y() / kMetresPerDegree;
  return {lat, lon0_ + en.x() / (kMetresPerDegree * longitude_scale(0.5 * (lat + lat0_)))};
}

FrameMap::FrameMap(const std::optional<geodesy::LocalFrame>& mission_frame, const Vec3& home_enu)
    : mission_(mission_frame),
      frame_(mission_frame ? mission_frame->to_geodetic(home_enu).lat_deg : 0.0,
             mission_frame ? mission_frame->to_geodetic(home_enu).lon_deg : 0.0),
      home_(home_enu) {}

Vec3 FrameMap::to_autopilot(const Vec3& enu) const {
  if (!mission_) return {enu.x() - home_.x(), enu.y() - home_.y(), enu.z()};
  const geodesy::Geodetic g = mission_->to_geodetic(enu);
  return frame_.from_geodetic(g.lat_deg, g.lon_deg, enu.z());
}

Vec3 FrameMap::to_enu(const Vec3& autopilot) const {
  if (!mission_) return {autopilot.x() + home_.x(), autopilot.y() + home_.y(), autopilot.z()};
  const Vec2 ll = frame_.to_geodetic(autopilot);
  const Vec2 en = mission_->to_enu(ll.x(), ll.y());
  return {en.x(), en.y(), autopilot.z()};
}

}  // namespace uavplan::autopilot
