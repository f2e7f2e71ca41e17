#pragma once
// Helpers of the planning tests (test_planning.cpp, test_plan_checks.cpp).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission_loader.hpp"

namespace uavplan::planning_fixture {

// The path's length summed here, segment by segment: not the cost model's.
inline double hand_length(const Path& path) {
  double length = 0;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) length += (path[j + 1] - path[j]).norm();
  return length;
}
// The length of the track ArduCopter flies of the path (the default autopilot):
// its corners cut, so within the polyline's length and a few metres of it.
inline double flown_length(const mission::Mission& m, const Path& path, const std::vector<double>& speeds = {}) {
  const auto flown = cost::CostModel(m).flown(path, speeds);
  EXPECT_TRUE(flown.has_value());
  EXPECT_LE(flown->length_m, hand_length(path) + 0.5);
  return flown->length_m;
}
inline mission::Mission orchard() {
  return mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml");
}

}  // namespace uavplan::planning_fixture
