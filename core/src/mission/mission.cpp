#include "uavplan/mission/mission.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "uavplan/io/number_text.hpp"

namespace uavplan::mission {

Vec3 Wind::velocity() const {
  // From phi (clockwise from north, +y): it blows towards phi + 180 deg.
  const double phi = from_deg * std::numbers::pi / 180;
  return {-speed_mps * std::sin(phi), -speed_mps * std::cos(phi), 0.0};
}

const char* to_string(EnergyModelKind model) { return model == EnergyModelKind::paper ? "paper" : "momentum"; }

std::string describe_position(const Mission& m, const Vec3& p) {
  std::ostringstream where;
  if (m.frame == Frame::geodetic && m.geo) {
    const auto g = m.geo->to_geodetic(p);
    // Degrees to 1e-9 (0.1 mm), heights to 0.1 mm: enough to tell any two apart.
    const auto deg = [](double v) { return io::number_text(std::round(v * 1e9) / 1e9); };
    const auto m4 = [](double v) { return io::number_text(std::round(v * 1e4) / 1e4); };
    where << "(lat " << deg(g.lat_deg) << ", lon " << deg(g.lon_deg) << ", "
          << m4(p.z() - m.world.terrain.height_at(p.x(), p.y())) << " m above the terrain)";
  } else {
    const auto m4 = [](double v) { return io::number_text(std::round(v * 1e4) / 1e4); };
    where << "(" << m4(p.x()) << ", " << m4(p.y()) << ", " << m4(p.z()) << ")";
  }
  return where.str();
}

}  // namespace uavplan::mission
