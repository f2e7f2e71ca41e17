// Reference routes (tangent visibility graph), presets and seeding (issue 7).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mission_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/planning/flight_repair.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"

using namespace uavplan;

namespace {

planning::RouteOptions exact() {
  planning::RouteOptions o;
  o.count = 1;
  o.margin_m = 0;
  return o;
}

// A wall of poles across x = 20 from y = 0 to 30, 2 m apart (r 1.2 + r_safe
// 0.5: the margins overlap), without the poles listed in `gaps`.
mission::Mission wall(std::initializer_list<int> gaps) {
  auto m = test::flat_mission();
  for (int i = 0; i <= 15; ++i)
    if (std::find(gaps.begin(), gaps.end(), i) == gaps.end()) test::add_cylinder(m, 20, 2.0 * i, 1.2, 10);
  return m;
}

}  // namespace

TEST(Routes, OneCircleBetweenStartAndGoalIsSolvedByHand) {
  auto m = test::flat_mission();
  m.start = {5, 15, 2};
  m.goal = {35, 15, 2};
  test::add_cylinder(m, 20, 15, 2.5, 10);  // R = 2.5 + 0.5 = 3, d = 15 from either end
  const double R = 3, d = 15;
  const double want = 2 * std::sqrt(d * d - R * R) + R * (M_PI - 2 * std::acos(R / d));
  const auto routes = planning::reference_routes(m, exact());
  ASSERT_EQ(routes.size(), 1u);
  EXPECT_NEAR(routes[0].length_2d_m, want, 1e-9);
  EXPECT_TRUE(routes[0].exact);
}

TEST(Routes, TheStraightLineWhenNothingIsInTheWay) {
  const auto m = test::flat_mission();
  const auto routes = planning::reference_routes(m, exact());
  ASSERT_EQ(routes.size(), 1u);
  EXPECT_NEAR(routes[0].length_2d_m, (m.goal - m.start).head<2>().norm(), 1e-12);
}

TEST(Routes, FindTheOneGapInAWall) {
  const auto m = wall({11});  // the gap between the poles at y = 20 and y = 24
  const auto routes = planning::reference_routes(m);
  ASSERT_FALSE(routes.empty());
  // The route crosses x = 20 inside the gap, and is clear of every pole.
  const auto& p = routes[0].polyline;
  bool crossed = false;
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    if ((p[i].x() - 20) * (p[i + 1].x() - 20) <= 0) {
      const double t = (20 - p[i].x()) / (p[i + 1].x() - p[i].x());
      const double y = p[i].y() + t * (p[i + 1].y() - p[i].y());
      crossed = y > 20 && y < 24;
    }
  EXPECT_TRUE(crossed);
  EXPECT_TRUE(cost::CostModel(m, 0.0).breakdown(p).flyable);
  EXPECT_FALSE(planning::no_route_reason(m));
}

TEST(Routes, AClosedWallHasNoRouteAndSaysSo) {
  auto m = wall({});
  test::add_cylinder(m, 20, 32, 1.2, 10);  // reaches the north edge too
  EXPECT_TRUE(planning::reference_routes(m).empty());
  const auto why = planning::no_route_reason(m);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("no route exists"), std::string::npos);
}

TEST(Routes, LowTreesDoNotBlockWhatCanBeFlownOver) {
  auto m = wall({});
  test::add_cylinder(m, 20, 32, 1.2, 10);
  for (auto& c : m.world.obstacles) c.height = 2.0;  // under z_max - r_safe = 3.5
  EXPECT_FALSE(planning::no_route_reason(m));
}

TEST(Routes, DenseForestWithAutoWaypointsPlansFlyable) {
  auto m = test::flat_mission();
  m.world.area.x_max_m = 100;
  m.world.area.y_max_m = 100;
  m.start = {2, 2, 2};
  m.goal = {98, 98, 2};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(6, 94);
  for (int k = 0; k < 150; ++k) test::add_cylinder(m, u(rng), u(rng), 0.8, 6);
  m.planner = planning::with_preset(m.planner, planning::kDefaultPreset, false);
  m.planner.waypoints = planning::resolved_waypoints(m);  // auto
  m.planner.islands = 1;
  m.planner.iterations = 40;
  ASSERT_GE(m.planner.waypoints, 1);
  const auto r = planning::plan_mission(
      m, {true}, optim::Termination(optim::Termination::Clock::now() + std::chrono::seconds(30)));
  EXPECT_TRUE(r.cost.flyable) << "min clearance " << r.cost.min_clearance_m;
}

TEST(Presets, AreRecordedAndTheUsersChoicesWin) {
  mission::PlannerSettings s;
  const auto d = planning::with_preset(s, "default", false);
  EXPECT_EQ(d.preset, "default");
  EXPECT_EQ(d.algorithm, "gepso");
  EXPECT_EQ(d.params.at("seed_routes"), 0.1);
  s.params["init_line"] = 0.3;
  EXPECT_EQ(planning::with_preset(s, "default", false).params.at("init_line"), 0.3);
  s.params.clear();
  s.algorithm = "pso";  // another algorithm keeps only the seeding options
  const auto p = planning::with_preset(s, "default", true);
  EXPECT_EQ(p.algorithm, "pso");
  EXPECT_TRUE(p.params.count("seed_routes"));
  EXPECT_FALSE(p.params.count("init_line"));
  const auto paper = planning::with_preset({}, "paper", false);
  EXPECT_TRUE(paper.params.empty());
  EXPECT_THROW(planning::with_preset({}, "fastest", false), std::invalid_argument);
}

TEST(Presets, TheDefaultReproducesWithTheSameSeed) {
  auto m = wall({7});
  m.planner = planning::with_preset(m.planner, "default", false);
  m.planner.islands = 2;
  m.planner.iterations = 20;
  const optim::Termination never(optim::Termination::Clock::now() + std::chrono::seconds(60));
  const auto a = planning::plan_mission(m, {}, never);
  const auto b = planning::plan_mission(m, {}, never);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.convergence, b.convergence);
  EXPECT_TRUE(a.cost.flyable);
}

TEST(Routes, TheSameTreeTwiceIsOneTree) {
  // Issue 18: two identical circles each covered the other's rim entirely,
  // so there was "no route" in an open field; 10,000 copies (YAML aliases)
  // took 1.65 GB in the tangent graph.
  auto once = test::flat_mission();
  test::add_cylinder(once, 20, 15, 2.5, 10);
  const auto a = planning::reference_routes(once, exact());
  ASSERT_EQ(a.size(), 1u);
  for (int copies : {2, 10000}) {
    auto many = once;
    for (int i = 1; i < copies; ++i) test::add_cylinder(many, 20, 15, 2.5, 10);
    const auto b = planning::reference_routes(many, exact());
    ASSERT_EQ(b.size(), 1u) << copies;
    EXPECT_NEAR(a[0].length_2d_m, b[0].length_2d_m, 1e-9) << copies;
  }
}

TEST(Routes, AConcaveFieldIsRoutedRoundItsReflexCorner) {
  // An L: the straight line from the right arm to the top arm leaves the
  // field; the shortest way bends at the reflex corner (30, 30).
  auto m = test::flat_mission();
  m.world.area.polygon = {{0, 0}, {80, 0}, {80, 30}, {30, 30}, {30, 80}, {0, 80}};
  m.world.area.x_max_m = m.world.area.y_max_m = 80;
  m.start = {70, 10, 2};
  m.goal = {10, 70, 2};
  const auto routes = planning::reference_routes(m, exact());
  ASSERT_FALSE(routes.empty());
  const double want = (Vec2(30, 30) - Vec2(70, 10)).norm() + (Vec2(10, 70) - Vec2(30, 30)).norm();
  EXPECT_NEAR(routes[0].length_2d_m, want, 0.05);  // the corner node sits 1 cm inside
  EXPECT_GE(routes[0].length_2d_m, want - 1e-9);
  EXPECT_LE(routes[0].length_2d_m - 2 * planning::kReflexCornerInsetM, want);  // what optimum prints as the bound
}

namespace {
// A 10 x 10 m clump of `n` trees (seeded) in the middle of a 200 m field,
// across the straight line from start to goal.
mission::Mission clump_mission(int n) {
  auto m = test::flat_mission();
  m.world.area.x_max_m = m.world.area.y_max_m = 200;
  m.start = {10, 10, 2};
  m.goal = {190, 190, 2};
  std::uint64_t state = 12345;
  const auto uniform = [&] {  // splitmix64: the same clump on every platform
    state += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < n; ++i) test::add_cylinder(m, 95 + 10 * uniform(), 95 + 10 * uniform(), 0.3, 8);
  return m;
}

// The least distance from a polyline to any tree's r + r_safe (negative: inside).
double route_clearance(const mission::Mission& m, const Path& route) {
  double least = INFINITY;
  for (std::size_t j = 0; j + 1 < route.size(); ++j)
    for (const auto& c : m.world.obstacles) {
      const Vec2 a = route[j].head<2>(), b = route[j + 1].head<2>();
      const double t = std::clamp((c.center - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      least = std::min(least, (a + t * (b - a) - c.center).norm() - c.radius - m.vehicle.safety_radius_m);
    }
  return least;
}
}  // namespace

TEST(Routes, AClumpOfTwoThousandTreesIsRoutedRoundOnEveryGraph) {
  // Issue 18: 2,000 trees in 10 x 10 m gave "no route exists" on the
  // large-map graph (each tree joined only to its nearest, all in the clump).
  auto m = clump_mission(2000);
  for (int i = 0; i < 40; ++i)  // trees along the field's edges: more than the exact graph takes
    for (double x : {3.0, 197.0}) test::add_cylinder(m, x, 5 + 4.7 * i, 0.3, 8);
  auto large = exact();
  large.full_graph_limit = 150;  // the nearest-neighbour graph for the whole map, exact in a corridor
  for (const auto& o : {exact(), large}) {
    const auto routes = planning::reference_routes(m, o);
    ASSERT_EQ(routes.size(), 1u) << o.full_graph_limit;
    EXPECT_GT(routes[0].length_2d_m, (m.goal - m.start).head<2>().norm());
    EXPECT_GE(route_clearance(m, routes[0].polyline), -1e-6);
  }
  // Round a clump of 10 m plus the margins, the detour is under 20 m.
  EXPECT_LT(planning::reference_routes(m, exact())[0].length_2d_m, (m.goal - m.start).head<2>().norm() + 20);
}

TEST(Routes, ATreeInsideABiggerOneChangesNothing) {
  auto big = test::flat_mission();
  test::add_cylinder(big, 20, 15, 4, 10);
  auto both = big;
  test::add_cylinder(both, 21, 15.5, 1, 10);    // inside the big one
  test::add_cylinder(both, 23.5, 15, 1.2, 10);  // crossing its rim: changes the way round
  const auto a = planning::reference_routes(big, exact()), b = planning::reference_routes(both, exact());
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_GE(b[0].length_2d_m, a[0].length_2d_m - 1e-9);
  EXPECT_GE(route_clearance(both, b[0].polyline), -1e-6);
}

namespace {
void set_polygon(mission::Mission& m, const geometry::Polygon& corners) {
  m.world.area.polygon = corners;
  m.world.area.x_min_m = m.world.area.y_min_m = INFINITY;
  m.world.area.x_max_m = m.world.area.y_max_m = -INFINITY;
  for (const Vec2& q : corners) {
    m.world.area.x_min_m = std::min(m.world.area.x_min_m, q.x());
    m.world.area.y_min_m = std::min(m.world.area.y_min_m, q.y());
    m.world.area.x_max_m = std::max(m.world.area.x_max_m, q.x());
    m.world.area.y_max_m = std::max(m.world.area.y_max_m, q.y());
  }
}

// 12 rows of 25 trees (r 1.3 m, 4.4 m apart in a row, rows 5 m apart), the
// start south-west of every tree and the goal north-east of all, the whole
// block and its field turned by `degrees` about the field's centre.
mission::Mission orchard_block(double degrees) {
  auto m = test::flat_mission();
  const double w = 24 * 4.4 + 20, d = 11 * 5.0 + 20;
  const double c = std::cos(degrees * M_PI / 180), s = std::sin(degrees * M_PI / 180);
  const Vec2 mid(w / 2, d / 2);
  const auto turn = [&](double x, double y) {
    if (degrees == 0) return Vec2(x, y);
    const Vec2 q(x - mid.x(), y - mid.y());
    return Vec2(mid.x() + c * q.x() - s * q.y(), mid.y() + s * q.x() + c * q.y());
  };
  m.world.area.x_max_m = w, m.world.area.y_max_m = d;
  if (degrees != 0) set_polygon(m, {turn(0, 0), turn(w, 0), turn(w, d), turn(0, d)});
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 25; ++i) {
      const Vec2 t = turn(10 + 4.4 * i, 10 + 5.0 * j);
      test::add_cylinder(m, t.x(), t.y(), 1.3, 6);
    }
  const Vec2 a = turn(3, 3), b = turn(w - 3, d - 3);
  m.start = {a.x(), a.y(), 2};
  m.goal = {b.x(), b.y(), 2};
  m.vehicle.warn_clearance_m = 0;
  return m;
}
}  // namespace

// Issue 29: from south-west of every tree the neighbour search never saw
// the nearest tree's cell, so `optimum` printed a route through it as exact
// (1.1 % short) and wrote a path into it; turned 37 degrees, the path
// touched a tree. On this block the old walk routed 143.14 m, 1.4 m
// through a tree, for the true 143.50 m. The route must keep out of every tree (so its length is
// that of a real way: never below the true optimum), and the path written
// as `optimum` writes it, with the warning margin off, must be flyable.
TEST(Routes, AnOrchardBlockFromSouthWestOfEveryTreeIsRoutedClearOfAll) {
  for (double degrees : {0.0, 37.0}) {
    const auto m = orchard_block(degrees);
    const auto best = planning::reference_routes(m, exact());
    ASSERT_EQ(best.size(), 1u) << degrees;
    EXPECT_TRUE(best[0].exact);
    EXPECT_GE(route_clearance(m, best[0].polyline), -1e-6) << degrees;
    EXPECT_GT(best[0].length_2d_m, (m.goal - m.start).head<2>().norm()) << degrees;
    auto near = exact();
    near.margin_m = 0.01;  // as `uavplan optimum` writes it with warn_clearance_m: 0
    const auto flown = planning::reference_routes(m, near);
    ASSERT_EQ(flown.size(), 1u) << degrees;
    EXPECT_GE(route_clearance(m, flown[0].polyline), 0.0) << degrees;
    const cost::CostModel scoring(m, 0.0);
    planning::ScoredPath path{0, flown[0].polyline, scoring.breakdown(flown[0].polyline), {}, 0};
    if (!path.cost.flyable) path = planning::repair_clearance(m, scoring, path);
    EXPECT_TRUE(path.cost.flyable) << degrees << ": min clearance " << path.cost.min_clearance_m;
    EXPECT_GE(path.cost.min_clearance_m, 0.0) << degrees;
  }
}

// A route from a point to itself (one vertex, or none) has no segment to
// spread waypoints over: every waypoint where the route is, not a division
// by zero (a visit point listed twice ended the planner by SIGFPE).
TEST(RouteToDecision, ARouteOfOnePointPutsEveryWaypointThere) {
  planning::ReferenceRoute route;
  route.polyline = {Vec3(3, 4, 2)};
  const std::vector<double> x = planning::route_to_decision(route, 4);
  ASSERT_EQ(x.size(), 12u);
  for (std::size_t i = 0; i < x.size(); i += 3) EXPECT_EQ(Vec3(x[i], x[i + 1], x[i + 2]), Vec3(3, 4, 2));
  route.polyline.clear();
  EXPECT_EQ(planning::route_to_decision(route, 2).size(), 6u);
}
