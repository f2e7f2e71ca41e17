// Worlds by content (services/common/world_store.hpp): a world's version is
// what it is, so one world is one version wherever it comes from (issue 27).
#include <gtest/gtest.h>

#include "convert.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "world_store.hpp"

using namespace uavplan;

namespace {
msg::WorldData orchard_world() {
  return dds::world_to_msg(mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml"));
}
msg::WorldSnapshot snapshot(const msg::WorldData& w, bool owned) {
  msg::WorldSnapshot s;
  s.version(dds::world_version(w));
  s.world(w);
  s.owned(owned);
  return s;
}
}  // namespace

TEST(WorldVersion, IsTheContent) {
  const auto a = orchard_world(), b = orchard_world();  // loaded twice: the same world
  EXPECT_EQ(dds::world_version(a), dds::world_version(b));
  EXPECT_NE(dds::world_version(a), 0u);
  auto moved = a;
  moved.obstacles()[3].x(moved.obstacles()[3].x() + 0.001);
  EXPECT_NE(dds::world_version(moved), dds::world_version(a));
  auto renamed = a;
  renamed.name("another-field");
  EXPECT_NE(dds::world_version(renamed), dds::world_version(a));
}

TEST(WorldVersion, TheDifferenceIsNamed) {
  const auto served = orchard_world();
  auto copy = served;
  copy.obstacles().erase(copy.obstacles().begin());
  const std::string why = dds::world_difference(served, copy);
  EXPECT_NE(why.find("only served: 'tree-01'"), std::string::npos) << why;
  EXPECT_EQ(why.find("area"), std::string::npos) << why;
}

TEST(WorldStore, KeepsTheRecentlyUsedAndNamesTheOwnedByZero) {
  dds::WorldStore store(2);
  auto a = orchard_world(), b = a, c = a;
  b.name("field-b");
  c.name("field-c");
  store.put(snapshot(a, true));
  store.put(snapshot(b, false));
  ASSERT_TRUE(store.find(0));
  EXPECT_EQ(store.find(0)->version(), dds::world_version(a));  // 0: the world model's own
  store.put(snapshot(c, false));                               // b is the least recently used
  EXPECT_FALSE(store.find(dds::world_version(b)));
  EXPECT_TRUE(store.find(dds::world_version(a)));
  EXPECT_TRUE(store.find(dds::world_version(c)));
  EXPECT_EQ(store.size(), 2u);
}

TEST(Bounded, CutsOnACharacterAndSaysSo) {
  EXPECT_EQ(dds::bounded("short", 10), "short");
  const std::string text = "tree \xc3\xa9\xc3\xa9\xc3\xa9 and more";  // two-byte UTF-8 letters
  EXPECT_EQ(dds::bounded(text, 10), "tree \xc3\xa9...");
  EXPECT_EQ(dds::bounded(text, 9), "tree ...");  // not half of the letter
}

TEST(Convert, SeedRoutesSurviveTheAssignment) {
  planning::ReferenceRoute route;
  route.polyline = {{0, 0, 2}, {10.125, -3.5, 2.25}, {20, 5, 2}};
  EXPECT_EQ(dds::route_from_msg(dds::route_to_msg(route)).polyline, route.polyline);
}
