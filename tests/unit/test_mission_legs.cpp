// Missions of several legs (issue 30): the order against brute force, no-fly
// zones in the cost and the checks, the loader's rules, a round trip and
// sorties that each keep the reserve.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "mission_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission_error.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/mission_legs.hpp"
#include "uavplan/planning/tour_order.hpp"

using namespace uavplan;

namespace {

planning::LegCostMatrix random_matrix(std::size_t points, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(1, 100);
  planning::LegCostMatrix c(points + 2, std::vector<double>(points + 2, 0.0));
  for (auto& row : c)
    for (double& x : row) x = u(rng);  // asymmetric, as legs with wind or climbs are
  return c;
}

double brute_force(const planning::LegCostMatrix& c) {
  std::vector<std::size_t> order(c.size() - 2);
  std::iota(order.begin(), order.end(), std::size_t{1});
  double best = INFINITY;
  do best = std::min(best, planning::tour_cost(c, order));
  while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(TourOrder, TheExactOrderIsTheBruteForceBest) {
  std::mt19937 rng(7);
  for (std::size_t n = 1; n <= 8; ++n)
    for (int trial = 0; trial < 5; ++trial) {
      const auto c = random_matrix(n, rng);
      const auto order = planning::best_order(c);
      EXPECT_TRUE(order.exact);
      EXPECT_EQ(order.visits.size(), n);
      EXPECT_NEAR(order.cost, brute_force(c), 1e-9) << n << " points, trial " << trial;
      EXPECT_NEAR(planning::tour_cost(c, order.visits), order.cost, 1e-9);
      EXPECT_LE(order.cost, planning::given_order(c).cost + 1e-9);
    }
}

TEST(TourOrder, BeyondTheExactLimitAHeuristicWithABound) {
  std::mt19937 rng(11);
  const auto c = random_matrix(planning::kExactOrderMaxPoints + 6, rng);
  const auto order = planning::best_order(c);
  EXPECT_FALSE(order.exact);
  auto sorted = order.visits;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i + 1);  // each point once
  EXPECT_LE(order.lower_bound, order.cost);
  EXPECT_LE(order.cost, planning::given_order(c).cost);
}

const char* kBase = R"(
name: legs
frame: enu
area: {size_m: [60, 40], height_m: 20}
start: {x: 5, y: 5, agl_m: 2}
obstacles:
  - {id: t1, x: 30, y: 20, radius_m: 1.5, height_m: 6}
vehicle: {safety_radius_m: 0.5}
planner: {particles: 30, iterations: 30, islands: 1}
)";

std::string with(const std::string& extra) { return std::string(kBase) + extra; }

TEST(MissionLegs, TheLoaderReadsVisitsARoundTripAndNoFlyZones) {
  const auto m = mission::load_mission_text(with(R"(goal: start
visit:
  order: best
  points:
    - {id: p1, x: 50, y: 10, agl_m: 2}
    - {id: beside, tree: t1, side_deg: 90, standoff_m: 1, agl_m: 3}
no_fly:
  - {id: shed, polygon_m: [[10, 30], [20, 30], [20, 38], [10, 38]], margin_m: 2}
)"),
                                            "legs.yaml");
  EXPECT_TRUE(m.round_trip);
  EXPECT_EQ(m.goal, m.start);
  ASSERT_EQ(m.visits.points.size(), 2u);
  EXPECT_EQ(m.visits.order, mission::VisitOrder::best);
  // East of the tree at r + r_safe + standoff = 3 m from its axis.
  EXPECT_NEAR(m.visits.points[1].position.x(), 33, 1e-9);
  EXPECT_NEAR(m.visits.points[1].position.y(), 20, 1e-9);
  EXPECT_NEAR(m.visits.points[1].position.z(), 3, 1e-9);
  ASSERT_EQ(m.world.prisms.size(), 1u);
  EXPECT_TRUE(m.world.prisms[0].no_fly);
  EXPECT_NEAR(m.world.prisms[0].buffer_m, 2 - 0.5, 1e-12);  // the margin beyond r_safe
}

TEST(MissionLegs, BadLegsAreRefusedNamingTheKey) {
  const auto refused = [](const std::string& text, const std::string& key) {
    try {
      (void)mission::load_mission_text(text, "legs.yaml");
      ADD_FAILURE() << "accepted: " << key;
    } catch (const mission::MissionError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  refused(with("goal: start\n"), "goal");  // a round trip of nothing
  refused(with("goal: {x: 50, y: 30, agl_m: 2}\nvisit: {points: [{tree: t9, agl_m: 2}]}\n"), "visit.points[0].tree");
  refused(with("goal: {x: 50, y: 30, agl_m: 2}\nvisit: {points: [{x: 30, y: 20, agl_m: 2}]}\n"), "visit.points[0]");
  refused(with("goal: {x: 50, y: 30, agl_m: 2}\nvisit: {points: [{x: 15, y: 34, agl_m: 2}]}\n"
               "no_fly: [{id: z, polygon_m: [[10, 30], [20, 30], [20, 38]]}]\n"),
          "visit.points[0]");
  refused(with("goal: {x: 50, y: 30, agl_m: 2}\nno_fly: [{id: z, polygon_m: [[0, 0], [10, 0], [10, 10], [0, 10]]}]\n"),
          "start");
  refused(with("goal: {x: 50, y: 30, agl_m: 2}\nvisit: {order: shortest, points: [{x: 50, y: 10, agl_m: 2}]}\n"),
          "visit.order");
  refused(with("goal: {x: 50, y: 30, agl_m: 2}\nsorties: many\n"), "sorties");
  // Said at the point's own line (the list's first line was named), and as a visit, not an end.
  refused(with("goal: {x: 50, y: 30, agl_m: 2}\nvisit:\n  points:\n    - {id: a, x: 20, y: 8, agl_m: 2}\n"
               "    - {id: b, x: 40, y: 8, agl_m: 9}\n"),
          "legs.yaml:14: visit.points[1].agl_m: is 9 m above the terrain, outside altitude_band_m [0.5, 4]: the "
          "flight stops there");
}

TEST(MissionLegs, ThePathThroughANoFlyZoneIsNeverFlyable) {
  auto m = test::flat_mission();
  m.vehicle.autopilot = mission::Autopilot::trapezoid;  // the polyline itself
  world::Prism zone;
  zone.id = "house";
  zone.footprint = {{15, 10}, {25, 10}, {25, 20}, {15, 20}};
  zone.height = 10'000;
  zone.no_fly = true;
  zone.buffer_m = 2 - m.vehicle.safety_radius_m;  // margin 2 m
  m.world.prisms.push_back(zone);
  m.world.settle_obstacles_on_terrain();
  const cost::CostModel cost(m);
  const auto through = cost.breakdown({{2, 15, 2}, {38, 15, 2}});
  EXPECT_GT(through.J_safe, 0);
  EXPECT_FALSE(through.collision_free);
  EXPECT_FALSE(through.flyable);
  // 1 m from the wall: outside the zone, inside its margin.
  const auto close = cost.breakdown({{2, 15, 2}, {14, 21, 2}, {26, 21, 2}, {38, 15, 2}});
  EXPECT_FALSE(close.collision_free);
  const auto clear = cost.breakdown({{2, 15, 2}, {12, 23, 2}, {28, 23, 2}, {38, 15, 2}});
  EXPECT_TRUE(clear.collision_free);
  EXPECT_EQ(clear.J_safe, 0);
  EXPECT_NEAR(clear.min_clearance_m, 3 - 2, 1e-9);  // 3 m from the wall, 2 m kept
}

TEST(MissionLegs, ARoundTripVisitsEveryPointAndComesHome) {
  const auto m = mission::load_mission_text(with(R"(goal: start
visit:
  order: best
  points:
    - {id: far, x: 50, y: 30, agl_m: 2}
    - {id: near, x: 20, y: 8, agl_m: 2}
)"),
                                            "legs.yaml");
  const auto plan = planning::plan_legs(m, {}, optim::Termination());
  ASSERT_EQ(plan.legs.size(), 3u);
  ASSERT_EQ(plan.sorties.size(), 1u);
  EXPECT_TRUE(plan.flyable);
  const auto& s = plan.sorties[0];
  EXPECT_LT((s.path.front() - m.start).norm(), 1e-9);
  EXPECT_LT((s.path.back() - m.start).norm(), 1e-9);
  EXPECT_TRUE(s.returns_to_start);
  ASSERT_EQ(s.visit_miss_m.size(), 2u);
  for (const double miss : s.visit_miss_m) EXPECT_LE(miss, 0.5);
  // The near point first: the other order flies the long way twice.
  EXPECT_EQ(planning::node_name(m, plan.order.visits.front()), "near");
  EXPECT_TRUE(plan.order.exact);
}

TEST(MissionLegs, SortiesEachKeepTheReserve) {
  const std::string points = R"(goal: start
visit:
  points:
    - {id: a, x: 55, y: 35, agl_m: 2}
    - {id: b, x: 55, y: 5, agl_m: 2}
    - {id: c, x: 5, y: 35, agl_m: 2}
)";
  // All three in one flight need ~18.8 kJ, over 80 % of 17 kJ (hover alone is ~222 W).
  const std::string battery = "  energy: {e_max_j: 17000, reserve: 0.2}\n";
  auto text = with(points);
  text.replace(text.find("vehicle: {safety_radius_m: 0.5}"), 31, "vehicle:\n  safety_radius_m: 0.5\n" + battery);
  const auto one = mission::load_mission_text(text, "legs.yaml");
  const auto single = planning::plan_legs(one, {}, optim::Termination());
  ASSERT_EQ(single.sorties.size(), 1u);
  EXPECT_FALSE(single.sorties[0].flight.within_battery);
  EXPECT_FALSE(single.flyable);

  const auto split = mission::load_mission_text(text + "sorties: auto\n", "legs.yaml");
  const auto plan = planning::plan_legs(split, {}, optim::Termination());
  ASSERT_GE(plan.sorties.size(), 2u);
  for (const auto& s : plan.sorties) {
    EXPECT_TRUE(s.flight.within_battery) << s.flight.energy_J << " J";
    EXPECT_LE(s.flight.energy_J, 0.8 * 17000);
    EXPECT_LT((s.path.front() - split.start).norm(), 1e-9);
    EXPECT_LT((s.path.back() - split.start).norm(), 1e-9);
  }
  EXPECT_TRUE(plan.flyable);
}

}  // namespace
