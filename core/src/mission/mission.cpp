#include "uavplan/mission/mission.hpp"

#include <cmath>
#include <numbers>

namespace uavplan::mission {

Vec3 Wind::velocity() const {
  // From phi (clockwise from north, +y): it blows towards phi + 180 deg.
  const double phi = from_deg * std::numbers::pi / 180;
  return {-speed_mps * std::sin(phi), -speed_mps * std::cos(phi), 0.0};
}

const char* to_string(EnergyModelKind model) { return model == EnergyModelKind::paper ? "paper" : "momentum"; }
const char* to_string(Autopilot autopilot) { return autopilot == Autopilot::trapezoid ? "trapezoid" : "arducopter"; }

}  // namespace uavplan::mission
