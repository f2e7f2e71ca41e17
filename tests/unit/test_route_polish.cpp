// Issue 29: the shortest tangent route, flown, offered beside the swarm's
// bests (route_polish.hpp). On an orchard block crossed diagonally the
// default plan was 1.035 x the exact optimum: the swarm crossed the rows at
// right angles.
#include <gtest/gtest.h>

#include "mission_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/planning/route_polish.hpp"

using namespace uavplan;

namespace {

// 4 rows of 9 trees (r 1.2 m, 4.8 m apart in a row, rows 6.2 m apart), the
// start south-west of every tree and the goal north-east of all: the
// shortest way threads the rows diagonally, through gaps 1.4 m wide at
// r + r_safe. The default preset, small enough for CI.
mission::Mission orchard_block() {
  auto m = test::flat_mission();
  m.world.area.x_max_m = 8 * 4.8 + 20;
  m.world.area.y_max_m = 3 * 6.2 + 20;
  m.start = {3, 3, 2};
  m.goal = {m.world.area.x_max_m - 3, m.world.area.y_max_m - 3, 2};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 9; ++i) test::add_cylinder(m, 10 + 4.8 * i + 0.1 * (j % 2), 10 + 6.2 * j, 1.2, 7);
  m.planner = planning::with_preset(m.planner, planning::kDefaultPreset, true);
  m.planner.waypoints = 0;  // auto
  m.planner.islands = 2;
  m.planner.particles = 40;
  m.planner.iterations = 40;
  return m;
}

// The exact energy-ignored optimum: the tangent graph's route at r + r_safe.
double optimum(const mission::Mission& m) {
  planning::RouteOptions exact;
  exact.count = 1;
  exact.margin_m = 0;
  return planning::reference_routes(m, exact).front().length_2d_m;
}

}  // namespace

TEST(RouteCandidates, AnOrchardBlockIsPlannedWithinOnePercentOfTheOptimum) {
  const auto m = orchard_block();
  planning::PlanOptions ignored;
  ignored.energy_ignored = true;
  const auto r = planning::plan_mission(m, ignored, {});
  ASSERT_TRUE(r.cost.flyable);
  EXPECT_GE(r.cost.min_clearance_m, planning::kRouteCandidateClearanceM);
  EXPECT_LE(r.cost.J_total, 1.01 * optimum(m));
}

TEST(RouteCandidates, KeepTheFloorAndComeOnlyWhenAsked) {
  auto m = orchard_block();
  const cost::CostModel cost(m, 0.0);
  for (const double floor_m : {planning::kRouteCandidateClearanceM, 0.3}) {
    const auto candidates = planning::route_candidates(m, cost, 7, floor_m);
    ASSERT_FALSE(candidates.empty()) << floor_m;
    for (const auto& c : candidates) {
      EXPECT_TRUE(c.cost.flyable);
      EXPECT_GE(c.cost.min_clearance_m, floor_m);
      EXPECT_EQ(c.island, 7);
      EXPECT_EQ(c.path.front(), m.start);
      EXPECT_EQ(c.path.back(), m.goal);
    }
  }
  m.planner.params["route_candidates"] = 0;
  EXPECT_TRUE(planning::route_candidates(m, cost, 0, planning::kRouteCandidateClearanceM).empty());
}
