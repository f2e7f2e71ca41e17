// The services' adapters (services/common/convert.hpp): what a mission
// says must reach the pool over DDS unchanged, or the pool plans another
// mission than the user's (the planning margin and the acceptance radius
// once stayed at their defaults there).
#include <gtest/gtest.h>

#include "convert.hpp"
#include "uavplan/mission/mission_loader.hpp"

using namespace uavplan;

TEST(Convert, EveryVehicleValueSurvivesTheRequest) {
  auto m = mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml");
  auto& v = m.vehicle;
  v.safety_radius_m = 0.7;
  v.cruise_speed_mps = 4.5;
  v.speed_range = mission::SpeedRange{2.0, 9.0};
  v.accel_max_mps2 = 1.7;
  v.climb_max_mps = 1.9;
  v.descent_max_mps = 1.1;
  v.airspeed_max_mps = 13;
  v.warn_clearance_m = 0;  // margin off
  v.wp_radius_m = 1.25;
  v.acceptance_radius_m = 3;
  const auto request = dds::request_from_mission(m, "r1", "c1", false);
  const auto back = dds::vehicle_from_msg(request.vehicle());
  EXPECT_EQ(back.safety_radius_m, 0.7);
  EXPECT_EQ(back.cruise_speed_mps, 4.5);
  ASSERT_TRUE(back.speed_range.has_value());
  EXPECT_EQ(back.speed_range->min_mps, 2.0);
  EXPECT_EQ(back.speed_range->max_mps, 9.0);
  EXPECT_EQ(back.accel_max_mps2, 1.7);
  EXPECT_EQ(back.climb_max_mps, 1.9);
  EXPECT_EQ(back.descent_max_mps, 1.1);
  EXPECT_EQ(back.airspeed_max_mps, 13);
  EXPECT_EQ(back.warn_clearance_m, 0);
  EXPECT_EQ(back.wp_radius_m, 1.25);
  EXPECT_EQ(back.acceptance_radius_m, 3);
}
