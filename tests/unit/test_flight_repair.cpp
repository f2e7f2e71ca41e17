// The repair after the search (flight_repair.hpp), on a map where it once
// failed: a fresh ridge map of the quality sweep, planned energy-aware, left
// a path 1-16 cm under the band because moving one segment's ends kept
// pushing its neighbour out.
#include <gtest/gtest.h>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/flight_repair.hpp"
#include "uavplan/planning/selection.hpp"

using namespace uavplan;

namespace {
mission::Mission ridge() {
  auto m = mission::load_mission_file(std::string(UAVPLAN_TEST_DATA) + "/ridge-repair/ridge.yaml");
  m.planner.params["repair_band"] = 1;
  return m;
}

// The path `uavplan plan` returned for the map (quality sweep, map seed 2,
// seed 5, energy-aware), out of the band on segment 7.
const Path kOutOfBand{{5.000050078596551, 25.31185729920392, 2.0001610049077025},
                      {11.01558155621304, 24.854366158952345, 2.4814322434176623},
                      {15.032928298626045, 24.55757174673074, 2.910379996566648},
                      {22.996917522728843, 23.977029503609963, 3.767666517721021},
                      {30.73367518945879, 23.397054736293374, 5.128364263436351},
                      {37.46069438716013, 22.87515658824879, 7.531981676439725},
                      {47.74411523665113, 22.779507868252153, 11.858756698622779},
                      {52.54030432640298, 22.733374048485157, 12.55190682603871},
                      {70.29289988406798, 22.583485441420855, 6.022769272727328},
                      {74.84106847736862, 22.556630283746294, 4.657292372800377},
                      {84.51052463986345, 22.514745796338232, 3.2988599739843054},
                      {94.99999425089442, 22.481347110311127, 2.0008990028170617}};
}  // namespace

TEST(FlightRepair, ARidgeWhereMovedEndsChaseEachOtherGetsWaypointsInTheBand) {
  auto m = ridge();
  m.vehicle.autopilot = mission::Autopilot::trapezoid;  // the repair of the polyline the stop's path was
  const cost::CostModel cost(m);
  const auto before = planning::score_island_best(cost, 0, kOutOfBand);
  ASSERT_FALSE(before.cost.within_band);
  ASSERT_TRUE(before.cost.collision_free);
  const auto after = planning::repair_for_flight(m, cost, before);
  EXPECT_TRUE(after.cost.flyable) << "within band " << after.cost.within_band;
  EXPECT_GT(after.path.size(), before.path.size());  // waypoints added, start and goal kept
  EXPECT_EQ(after.path.front(), kOutOfBand.front());
  EXPECT_EQ(after.path.back(), kOutOfBand.back());
}

TEST(FlightRepair, NothingIsRepairedUnlessTheMissionAsks) {
  auto m = ridge();
  m.planner.params.erase("repair_band");
  const cost::CostModel cost(m);
  const auto before = planning::score_island_best(cost, 0, kOutOfBand);
  EXPECT_EQ(planning::repair_for_flight(m, cost, before).path, kOutOfBand);
}
