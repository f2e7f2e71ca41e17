// The neighbour search under the route graph and the clearance checker
// (geometry/centre_grid.hpp) against brute force (issue 29).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "uavplan/geometry/centre_grid.hpp"

using uavplan::Vec2;
using uavplan::geometry::CentreGrid;

namespace {

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

struct Layout {
  std::string name;
  std::vector<Vec2> points;
  Vec2 lo, hi;  // the points' bounding box
};

// Uniform, a long thin strip, a clump in a wide field, rows, one point.
std::vector<Layout> layouts(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Layout> out;
  const auto add = [&](std::string name, std::vector<Vec2> pts) {
    Layout l{std::move(name), std::move(pts), Vec2(INFINITY, INFINITY), Vec2(-INFINITY, -INFINITY)};
    for (const Vec2& p : l.points) l.lo = l.lo.cwiseMin(p), l.hi = l.hi.cwiseMax(p);
    out.push_back(std::move(l));
  };
  for (int n : {5, 60, 400}) {
    std::vector<Vec2> pts;
    for (int k = 0; k < n; ++k) pts.emplace_back(100 * u(rng), 80 * u(rng));
    add("uniform " + std::to_string(n), pts);
  }
  std::vector<Vec2> strip, clump, rows;
  for (int k = 0; k < 300; ++k) strip.emplace_back(2500 * u(rng), 40 * u(rng));
  for (int k = 0; k < 200; ++k) clump.emplace_back(48 + 4 * u(rng), 48 + 4 * u(rng));
  clump.emplace_back(0, 0), clump.emplace_back(100, 100);  // the field's corners: a wide grid of one dense cell
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 25; ++i) rows.emplace_back(10 + 4 * i, 10 + 6 * j);
  add("strip", strip);
  add("clump", clump);
  add("orchard rows", rows);
  add("one point", {Vec2(3, 4)});
  return out;
}

// A point in quadrant q (0..3: SW, SE, NW, NE) round the layout: outside its
// box, beyond the corner, or (q >= 4) anywhere in or near it.
Vec2 somewhere(const Layout& l, int q, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const Vec2 size = (l.hi - l.lo).cwiseMax(Vec2(1, 1));
  if (q >= 4) return l.lo - 0.2 * size + Vec2(1.4 * size.x() * u(rng), 1.4 * size.y() * u(rng));
  const double out_x = (0.02 + 0.3 * u(rng)) * size.x(), out_y = (0.02 + 0.3 * u(rng)) * size.y();
  return {q % 2 == 0 ? l.lo.x() - out_x : l.hi.x() + out_x, q < 2 ? l.lo.y() - out_y : l.hi.y() + out_y};
}

}  // namespace

// Every point within reach of the segment is visited, and each at most
// once, for segments from and to every quadrant round the layout, points
// (a == b) among them. The walk it replaced skipped cells whenever the
// clamped lower-left cell of its block did not change: from south-west of
// every tree it never saw the nearest tree's cell.
TEST(CentreGrid, EachNearVisitsEveryPointWithinReachOnRandomLayouts) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0, 1);
  for (const Layout& l : layouts(rng)) {
    const double min_cell = 2.0 * (0.3 + 1.5 * u(rng));
    const CentreGrid grid(l.points, min_cell);
    int missed = 0, twice = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const Vec2 a = somewhere(l, trial % 5, rng);
      const Vec2 b = trial % 7 == 0 ? a : somewhere(l, (trial / 5) % 5, rng);
      const double reach = (trial % 3 == 0 ? 0.5 : 1.0) * min_cell * u(rng) + (trial % 11 == 0 ? 3 * min_cell : 0.0);
      std::vector<int> seen(l.points.size(), 0);
      ASSERT_TRUE(grid.each_near(a, b, reach, [&](std::size_t k) { return ++seen[k], true; }));
      for (std::size_t k = 0; k < l.points.size(); ++k) {
        if (seen[k] > 1) ++twice;
        if (segment_distance(l.points[k], a, b) <= reach && seen[k] == 0 && ++missed <= 3)
          ADD_FAILURE() << l.name << ": point " << k << " (" << l.points[k].transpose() << ") lies "
                        << segment_distance(l.points[k], a, b) << " m from the segment (" << a.transpose() << ") - ("
                        << b.transpose() << "), reach " << reach << ", and was not visited";
      }
    }
    EXPECT_EQ(missed, 0) << l.name;
    EXPECT_EQ(twice, 0) << l.name << ": points visited more than once";
  }
}

TEST(CentreGrid, EachNearStopsWhenVisitSaysSo) {
  std::vector<Vec2> pts;
  for (int k = 0; k < 50; ++k) pts.emplace_back(k, 0);
  const CentreGrid grid(pts, 1);
  int visits = 0;
  EXPECT_FALSE(grid.each_near(Vec2(0, 0), Vec2(49, 0), 1, [&](std::size_t) { return ++visits < 3; }));
  EXPECT_EQ(visits, 3);
}

// The k nearest by |p - point| - radius, exactly, from in and around the layout.
TEST(CentreGrid, NearestAreTheBruteForceNearest) {
  std::mt19937_64 rng(2929);
  std::uniform_real_distribution<double> u(0, 1);
  for (const Layout& l : layouts(rng)) {
    std::vector<double> radius(l.points.size());
    for (double& r : radius) r = 1.5 * u(rng);
    const CentreGrid grid(l.points, 3.0);
    for (int trial = 0; trial < 100; ++trial) {
      const Vec2 p = somewhere(l, trial % 5, rng);
      const std::size_t k = 1 + static_cast<std::size_t>(trial % 9);
      const auto key = [&](std::size_t m) { return (l.points[m] - p).norm() - radius[m]; };
      const auto got = grid.nearest(p, k, 1.5, [&](std::size_t m) { return radius[m]; });
      std::vector<double> all;
      for (std::size_t m = 0; m < l.points.size(); ++m) all.push_back(key(m));
      std::sort(all.begin(), all.end());
      ASSERT_EQ(got.size(), std::min(k, l.points.size())) << l.name;
      for (std::size_t m = 0; m < got.size(); ++m) EXPECT_NEAR(key(got[m]), all[m], 1e-9) << l.name << " #" << m;
    }
  }
}

TEST(CentreGrid, ANonFiniteQueryVisitsEveryPoint) {
  const CentreGrid grid({Vec2(0, 0), Vec2(10, 0), Vec2(0, 10)}, 1);
  std::set<std::size_t> seen;
  grid.each_near(Vec2(NAN, 0), Vec2(1, 1), 1, [&](std::size_t k) { return seen.insert(k), true; });
  EXPECT_EQ(seen.size(), 3u);
}
