#pragma once
// A 2-D route lifted into the altitude band over the terrain. Internal to
// planning (reference_routes.cpp).
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::planning::detail {

/// The route at a height above the terrain going linearly from the start's
/// to the goal's along it, with points added where the terrain under a
/// segment bends away from its chord by more than a quarter of the band;
/// start and goal exactly the mission's.
Path lift(const mission::Mission& m, const std::vector<Vec2>& route_2d);

}  // namespace uavplan::planning::detail
