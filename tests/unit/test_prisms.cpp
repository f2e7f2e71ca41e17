// Prism obstacles (buildings, issue 28): the exact segment tests against
// brute force, the J_safe term, the checks and the reference routes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mission_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/world/clearance.hpp"
#include "uavplan/world/prism.hpp"

namespace uavplan {
namespace {

// An L-shaped building (concave), 4 m high on flat ground at 0.
world::Prism l_shape(double x = 10, double y = 10) {
  world::Prism p;
  p.id = "barn";
  p.footprint =
      world::normalized_footprint({{x, y}, {x + 8, y}, {x + 8, y + 3}, {x + 3, y + 3}, {x + 3, y + 8}, {x, y + 8}});
  p.height = 4;
  return p;
}

double point_boundary_distance(const geometry::Polygon& f, const Vec2& p) {
  double best = INFINITY;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Vec2 a = f[i], b = f[(i + 1) % f.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - p).norm());
  }
  return best;
}

// The signed distance of a point to the solid, by its definition.
double point_signed_distance(const world::Prism& prism, const Vec3& p) {
  const bool over = geometry::contains(prism.footprint, p.head<2>());
  const double d2 = point_boundary_distance(prism.footprint, p.head<2>());
  const double dz = p.z() - prism.top_z();
  if (dz <= 0) return over ? -std::min(d2, -dz) : d2;
  return over ? dz : std::sqrt(d2 * d2 + dz * dz);
}

TEST(Prisms, TheSegmentDistanceIsTheLeastOfItsPointsAndItsSignIsExact) {
  const world::Prism prism = l_shape();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(2, 26), z(0, 9);
  int inside = 0, outside = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 a(xy(rng), xy(rng), z(rng)), b(xy(rng), xy(rng), z(rng));
    double sampled = INFINITY;
    constexpr int kSamples = 4000;
    for (int i = 0; i <= kSamples; ++i)
      sampled = std::min(sampled, point_signed_distance(prism, a + (b - a) * (1.0 * i / kSamples)));
    const double exact = world::segment_signed_distance(prism, a, b);
    const double spacing = (b - a).norm() / kSamples;
    if (sampled > spacing) {
      ++outside;
      // Outside: the exact minimum, never above a sample, within a step below.
      EXPECT_LE(exact, sampled + 1e-9) << k;
      EXPECT_GE(exact, sampled - spacing) << k;
    } else if (sampled < -spacing) {
      ++inside;
      EXPECT_LT(exact, 0) << k;  // the sign; the depth is a lower bound
      EXPECT_GE(exact, sampled - spacing) << k;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 1000);
}

TEST(Prisms, TheCostIsTheLengthInsideTheWidenedFootprintTimesTheDepth) {
  const world::Prism prism = l_shape();
  const double r = 0.5;
  // Along y = 11.5 at 2 m: through the foot of the L, 8 m inside the
  // footprint, 9 m inside the widened one; 1.5 m deep at the middle.
  EXPECT_NEAR(world::segment_prism_cost(prism, {0, 11.5, 2}, {30, 11.5, 2}, r), 9.0 * (0.5 + 1.5), 1e-9);
  // 0.3 m south of the wall: 8 m along it plus the two corner arcs'
  // chords (2 sqrt(0.25 - 0.09) = 0.8), 0.2 m deep into the margin.
  EXPECT_NEAR(world::segment_prism_cost(prism, {0, 9.7, 2}, {30, 9.7, 2}, r), (8 + 0.8) * 0.2, 1e-9);
  EXPECT_EQ(world::segment_prism_cost(prism, {0, 9.4, 2}, {30, 9.4, 2}, r), 0);        // r_safe away
  EXPECT_EQ(world::segment_prism_cost(prism, {0, 11.5, 4.6}, {30, 11.5, 4.6}, r), 0);  // above top + r_safe
  EXPECT_GT(world::segment_prism_cost(prism, {0, 11.5, 4.4}, {30, 11.5, 4.4}, r), 0);  // inside r_safe of the roof
  // The courtyard of the L is outside the footprint: 1 m from both walls.
  EXPECT_EQ(world::segment_prism_cost(prism, {14, 14, 2}, {16, 16, 2}, r), 0);
  // Deeper costs more: the optimiser has a slope to follow out.
  EXPECT_LT(world::segment_prism_cost(prism, {0, 10.4, 2}, {30, 10.4, 2}, r),
            world::segment_prism_cost(prism, {0, 11.0, 2}, {30, 11.0, 2}, r));
}

TEST(Prisms, ThePathThroughABarnCollidesAndCostsAndTheOneRoundItDoesNot) {
  auto m = test::flat_mission();
  m.world.prisms.push_back(l_shape());
  m.world.settle_obstacles_on_terrain();
  m.vehicle.autopilot = mission::Autopilot::trapezoid;  // the polyline flown: its clearance exactly
  const cost::CostModel cost(m);
  const Path through{{2, 12, 2}, {38, 12, 2}};
  const auto b = cost.breakdown(through);
  EXPECT_GT(b.J_safe, 0);
  EXPECT_FALSE(b.collision_free);
  EXPECT_FALSE(b.flyable);
  const auto near = cost.clearance().closest_approach(through);
  ASSERT_TRUE(near);
  EXPECT_TRUE(near->prism);
  EXPECT_EQ(near->obstacle, 0u);
  const Path round{{2, 12, 2}, {9, 19, 2}, {19, 19, 2}, {38, 12, 2}};
  const auto c = cost.breakdown(round);
  EXPECT_EQ(c.J_safe, 0);
  EXPECT_TRUE(c.collision_free);
  EXPECT_NEAR(c.min_clearance_m, 1 - 0.5, 1e-12);  // (9, 19) -> (19, 19) passes 1 m north of the arm
  // ArduCopter's flight of it cuts the corners towards the barn: less room, still clear.
  m.vehicle.autopilot = mission::Autopilot::arducopter;
  const auto flown = cost::CostModel(m).breakdown(round);
  EXPECT_LT(flown.min_clearance_m, c.min_clearance_m - 0.05);
  EXPECT_TRUE(flown.collision_free);
}

TEST(Prisms, TheRoutesGoRoundABuildingAtItsSafetyRadius) {
  auto m = test::flat_mission();
  m.start = {2, 15, 2};
  m.goal = {38, 15, 2};
  world::Prism barn;
  barn.id = "barn";
  barn.footprint = {{15, 8}, {25, 8}, {25, 22}, {15, 22}};
  barn.height = 6;
  m.world.prisms.push_back(barn);
  m.world.settle_obstacles_on_terrain();
  planning::RouteOptions o;
  o.margin_m = 0;
  const auto routes = planning::reference_routes(m, o);
  ASSERT_FALSE(routes.empty());
  // By hand: tangents from start and goal to the corner circles (r_safe
  // 0.5) at (15, 8) or (15, 22), the offset edge between, the arcs.
  const double r = 0.5;
  const Vec2 s(2, 15), c(15, 22);
  const double d = (c - s).norm(), tangent = std::sqrt(d * d - r * r);
  const double to_corner = std::atan2(c.y() - s.y(), c.x() - s.x()) + std::asin(r / d);  // the tangent's heading
  const double arc = r * (to_corner - 0);  // turn from that heading to east along the offset edge
  EXPECT_NEAR(routes.front().length_2d_m, 2 * (tangent + arc) + 10, 1e-6);
  const cost::CostModel cost(m);
  const auto b = cost.breakdown(planning::reference_routes(m).front().polyline);  // with the 5 cm margin
  EXPECT_TRUE(b.collision_free);
  EXPECT_EQ(b.J_safe, 0);
  // A wall of two buildings with no gap: no route, and the reason says so.
  world::Prism wall = barn;
  wall.footprint = {{15, 0}, {25, 0}, {25, 12}, {15, 12}};
  m.world.prisms[0].footprint = {{15, 11}, {25, 11}, {25, 30}, {15, 30}};
  m.world.prisms.push_back(wall);
  m.world.settle_obstacles_on_terrain();
  EXPECT_TRUE(planning::reference_routes(m, o).empty());
  ASSERT_TRUE(planning::no_route_reason(m));
  EXPECT_NE(planning::no_route_reason(m)->find("building"), std::string::npos);
}

TEST(Prisms, AConcaveBuildingIsRoundedOnItsConvexCorners) {
  auto m = test::flat_mission();
  m.start = {2, 2, 2};
  m.goal = {30, 30, 2};
  m.world.area.x_max_m = 40;
  m.world.area.y_max_m = 40;
  m.world.prisms.push_back(l_shape(8, 8));
  m.world.prisms.back().footprint =
      world::normalized_footprint({{8, 8}, {24, 8}, {24, 12}, {12, 12}, {12, 24}, {8, 24}});  // an L in the way
  m.world.settle_obstacles_on_terrain();
  const auto routes = planning::reference_routes(m);
  ASSERT_FALSE(routes.empty());
  const cost::CostModel cost(m);
  for (const auto& r : routes) {
    const auto b = cost.breakdown(r.polyline);
    EXPECT_TRUE(b.collision_free);
    EXPECT_GE(b.min_clearance_m, 0.02);  // the routes keep half the 5 cm margin
  }
}

TEST(Prisms, ThePlanningMarginWidensABuildingButNotOverTheEnds) {
  auto m = test::flat_mission();
  m.planner.params["margin"] = 1;
  m.vehicle.warn_clearance_m = 1;
  m.start = {2, 15, 2};
  m.goal = {38, 15, 2};
  world::Prism shed;
  shed.footprint = {{3.2, 14}, {6, 14}, {6, 16}, {3.2, 16}};  // 1.2 m from the start
  shed.height = 3;
  m.world.prisms.push_back(shed);
  m.world.settle_obstacles_on_terrain();
  const auto searched = planning::searched_mission(m, false);
  ASSERT_EQ(searched.mission.world.prisms.size(), 1u);
  const auto& wide = searched.mission.world.prisms[0];
  EXPECT_GT(wide.buffer_m, 0);
  EXPECT_LE(wide.buffer_m, 1.2 - 0.5 - 0.01 + 1e-12);  // the start stays 1 cm outside the wider shed
  EXPECT_GE(world::segment_signed_distance(wide, m.start, m.start) - 0.5, 0.01 - 1e-12);
}

TEST(Prisms, AMissionListsABuildingByItsCornersAndKeepsTheEndsOutOfIt) {
  const std::string base =
      "frame: enu\narea: {size_m: [40, 30], height_m: 20}\nstart: {x: 2, y: 15, agl_m: 2}\ngoal: {x: 38, y: 15, "
      "agl_m: 2}\nobstacles:\n  - {id: barn, polygon_m: [[15, 22], [25, 22], [25, 8], [15, 8]], height_m: 6}\n";
  const auto m = mission::load_mission_text(base, "barn.yaml");
  ASSERT_EQ(m.world.prisms.size(), 1u);
  EXPECT_EQ(m.world.prisms[0].id, "barn");
  EXPECT_GT(geometry::twice_signed_area(m.world.prisms[0].footprint), 0);  // made counter-clockwise
  EXPECT_EQ(m.world.prisms[0].top_z(), 6);
  const auto refused = [&](const std::string& text) {
    try {
      (void)mission::load_mission_text(text, "barn.yaml");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  std::string inside = base;
  inside.replace(inside.find("x: 2, y: 15"), 11, "x: 14.7, y: 15");
  EXPECT_NE(refused(inside).find("of building 'barn'"), std::string::npos) << refused(inside);
  std::string bowtie = base;
  bowtie.replace(bowtie.find("[[15, 22], [25, 22], [25, 8], [15, 8]]"), 38, "[[15, 22], [25, 8], [25, 22], [15, 8]]");
  EXPECT_NE(refused(bowtie).find("obstacles[0].polygon_m"), std::string::npos) << refused(bowtie);
}

TEST(Prisms, TheHighestTerrainUnderTheFootprintIsItsBase) {
  world::ElevationGrid g;
  g.cols = g.rows = 5;
  g.cell_size = 10;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) g.z.push_back(r * 5 + c);
  const auto t = world::Terrain::grid(g);
  // Cells touching [12, 18] x [12, 18]: columns and rows 1..2, highest corner 12.
  EXPECT_EQ(world::highest_terrain_under(t, {{12, 12}, {18, 12}, {18, 18}, {12, 18}}), 12);
  EXPECT_EQ(world::highest_terrain_under(world::Terrain::flat(3), {{0, 0}, {1, 0}, {0, 1}}), 3);
}

}  // namespace
}  // namespace uavplan
