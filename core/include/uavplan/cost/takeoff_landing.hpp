#pragma once
// What a vehicle file flies around the path: TAKEOFF from the ground to the
// start's height and LAND from the goal's (ArduCopter's defaults:
// LAND_SPEED 0.5 m/s below LAND_ALT_LOW 10 m, the descent limit above), each
// at hover power. The battery's reserve is what is left on landing, so
// under `autopilot: arducopter` within_battery counts them (cost-model.md
// 4f: every check on the flight the autopilot makes of the file).
#include "uavplan/cost/energy_model.hpp"
#include "uavplan/geometry/vec.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

struct TakeoffLanding {
  double takeoff_s = 0;  ///< s, from the ground to `from`'s height above it
  double landing_s = 0;  ///< s, from `to`'s height to the ground
  double energy_j = 0;   ///< J, both at hover power in the mission's wind
};

/// Taking off to `from` and landing from `to` (points of the mission's ENU frame).
[[nodiscard]] TakeoffLanding takeoff_landing(const mission::Mission& m, const EnergyModel& energy, const Vec3& from,
                                             const Vec3& to);
/// The same for the mission's start and goal.
[[nodiscard]] TakeoffLanding takeoff_landing(const mission::Mission& m, const EnergyModel& energy);

}  // namespace uavplan::cost
