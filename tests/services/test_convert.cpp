// The services' adapters (services/common/convert.hpp): what a mission
// says must reach the pool over DDS unchanged, or the pool plans another
// mission than the user's (the planning margin and the acceptance radius
// once stayed at their defaults there).
#include <gtest/gtest.h>

#include <limits>

#include "convert.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "validation.hpp"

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

// Issue 30: a mission of several legs crosses as one request, its points,
// order, round trip, sorties and hold unchanged, and its no-fly zone (a
// prism) with the world; the estimator checks what it cannot trust.
TEST(Convert, AMissionOfSeveralLegsSurvivesTheRequest) {
  const auto m = mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard-inspection.yaml");
  ASSERT_EQ(m.visits.points.size(), 12u);
  ASSERT_FALSE(m.world.prisms.empty());
  const auto request = dds::mission_request_from(m, dds::request_from_mission(m, "r1", "c1", false));
  EXPECT_FALSE(dds::check_mission_request(request).has_value());
  const auto world = dds::world_to_msg(m);
  EXPECT_FALSE(dds::check_world(world).has_value());
  const auto back = dds::mission_from_mission_request(request, world);
  ASSERT_EQ(back.visits.points.size(), m.visits.points.size());
  for (std::size_t i = 0; i < m.visits.points.size(); ++i) {
    EXPECT_EQ(back.visits.points[i].id, m.visits.points[i].id);
    EXPECT_EQ(back.visits.points[i].position, m.visits.points[i].position);
  }
  EXPECT_EQ(back.visits.order, m.visits.order);
  EXPECT_EQ(back.visits.hold_s, m.visits.hold_s);
  EXPECT_EQ(back.round_trip, m.round_trip);
  EXPECT_EQ(back.sorties, m.sorties);
  ASSERT_EQ(back.world.prisms.size(), m.world.prisms.size());
  const auto& zone = back.world.prisms.front();
  EXPECT_TRUE(zone.no_fly);
  EXPECT_EQ(zone.id, m.world.prisms.front().id);
  EXPECT_EQ(zone.buffer_m, m.world.prisms.front().buffer_m);
  EXPECT_EQ(zone.footprint, m.world.prisms.front().footprint);
}

TEST(Validation, AMissionRequestIsCheckedOnArrival) {
  const auto m = mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard-inspection.yaml");
  const auto good = dds::mission_request_from(m, dds::request_from_mission(m, "r1", "c1", false));
  auto none = good;
  none.visits().clear();
  EXPECT_TRUE(dds::check_mission_request(none).has_value());
  auto twice = good;
  twice.visits()[1].id(twice.visits()[0].id());
  EXPECT_TRUE(dds::check_mission_request(twice).has_value());
  auto far = good;
  far.visits()[2].position().x(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(dds::check_mission_request(far).has_value());
  auto hold = good;
  hold.hold_s(-1);
  EXPECT_TRUE(dds::check_mission_request(hold).has_value());
  auto world = dds::world_to_msg(m);
  world.prisms()[0].footprint().resize(2);
  EXPECT_TRUE(dds::check_world(world).has_value());
  // A forged answer naming nodes the mission does not have.
  msg::MissionResult r;
  msg::MissionLeg leg;
  leg.from_node(0);
  leg.to_node(14);  // 12 points: nodes 0..13
  r.legs().push_back(leg);
  EXPECT_TRUE(dds::check_mission_result(r, 12).has_value());
  r.legs()[0].to_node(13);
  EXPECT_FALSE(dds::check_mission_result(r, 12).has_value());
}
