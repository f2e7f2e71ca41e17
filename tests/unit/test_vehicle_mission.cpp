// Vehicle files read as ArduCopter flies them (issue 28): holds, DO_JUMP,
// TAKEOFF's ignored position, LAND and RTL, the items that move nothing,
// and the refusals that name the row.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "uavplan/cost/held_flight.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/vehicle_mission.hpp"
#include "uavplan/mission/mission_loader.hpp"

namespace uavplan {
namespace {

const mission::Mission& orchard() {
  static const mission::Mission m = mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml");
  return m;
}

// Start, two inner points, goal (the straight line bent once; trees do not matter here).
Path sample_path() {
  const auto& m = orchard();
  const Vec3 a = m.start, b = m.goal;
  return {a, a + 0.3 * (b - a) + Vec3(0, 4, 0), a + 0.6 * (b - a) + Vec3(0, -3, 0.5), b};
}

// The rows of the .waypoints uavplan writes, as fields.
std::vector<std::vector<std::string>> rows_of(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string x; std::getline(fields, x, '\t');) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

std::string text_of(std::vector<std::vector<std::string>> rows) {
  std::string out = "QGC WPL 110\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i][0] = std::to_string(i);
    for (std::size_t k = 0; k < rows[i].size(); ++k) out += rows[i][k] + (k + 1 < rows[i].size() ? "\t" : "\n");
  }
  return out;
}

std::vector<std::string> item(int command, double p1 = 0, double p2 = 0, double lat = 0, double lon = 0,
                              double alt = 0) {
  auto text = [](double v) {
    std::ostringstream s;
    s.precision(12);
    s << v;
    return s.str();
  };
  return {"0", "0", "3", std::to_string(command), text(p1), text(p2), "0", "0", text(lat), text(lon), text(alt), "1"};
}

std::string refusal(const std::string& text) {
  try {
    (void)io::read_vehicle_mission(orchard(), "m.waypoints", text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(read)";
}

TEST(VehicleMission, ReadsBackWhatUavplanWritesAsOneFlightWithoutStops) {
  const auto& m = orchard();
  const Path path = sample_path();
  for (const std::string& text : {io::to_qgc_wpl(m, path), io::to_qgc_plan(m, path)}) {
    const auto v = io::read_vehicle_mission(m, "file", text);
    ASSERT_EQ(v.path.size(), path.size());
    for (std::size_t i = 0; i < path.size(); ++i) EXPECT_LT((v.path[i] - path[i]).norm(), 1e-3) << i;
    EXPECT_EQ(v.end, io::MissionEnd::land);
    EXPECT_EQ(std::count(v.stop.begin(), v.stop.end(), true), 2);  // at rest at the ends only
    EXPECT_EQ(v.commanded.size(), path.size() - 1);
  }
}

TEST(VehicleMission, TakeoffIsAboveHomeWhateverItsPositionAndZeroKeepsThePosition) {
  const auto& m = orchard();
  auto rows = rows_of(io::to_qgc_wpl(m, sample_path()));
  rows[1][8] = rows[1][9] = "0";  // Mission Planner's TAKEOFF: lat, lon 0, 0
  // A waypoint at 0, 0 with an altitude: a climb where the vehicle is.
  rows.insert(rows.begin() + 3, item(16, 0, 0, 0, 0, 3.5));
  const auto v = io::read_vehicle_mission(m, "m.waypoints", text_of(rows));
  EXPECT_LT((v.path.front() - m.start).norm(), 1e-3);
  ASSERT_GE(v.path.size(), 3u);
  EXPECT_LT((v.path[1].head<2>() - v.path[0].head<2>()).norm(), 1e-9);
  EXPECT_NEAR(v.path[1].z(), 3.5, 1e-9);
}

TEST(VehicleMission, AHoldStopsTheVehicleAndCostsHoverTime) {
  auto m = orchard();
  m.vehicle.autopilot = mission::Autopilot::trapezoid;  // 4c's profile: the pieces' sum exactly
  auto rows = rows_of(io::to_qgc_wpl(m, sample_path()));
  std::size_t second = 0;
  for (std::size_t i = 0, seen = 0; i < rows.size(); ++i)
    if (rows[i][3] == "16" && i > 0 && ++seen == 2) second = i;
  rows[second][4] = "30.7";  // ArduCopter keeps whole seconds: 30
  const auto v = io::read_vehicle_mission(m, "m.waypoints", text_of(rows));
  EXPECT_EQ(v.hold_s[2], 30);
  EXPECT_TRUE(v.stop[2]);
  const cost::CostModel cost(m);
  const auto held = cost::breakdown_with_stops(m, cost, v.path, {}, v.stop, v.hold_s);
  const auto straight = cost.breakdown(v.path);
  const Path first(v.path.begin(), v.path.begin() + 3), rest(v.path.begin() + 2, v.path.end());
  const auto a = cost.energy().fly(first), b = cost.energy().fly(rest);
  EXPECT_NEAR(held.flight_time_s, a.time_s + b.time_s + 30, 1e-9);
  EXPECT_NEAR(held.energy_J, a.energy_j + b.energy_j + 30 * cost::hover_power_w(m, cost.energy()), 1e-6);
  EXPECT_GT(held.flight_time_s, straight.flight_time_s + 30);  // the stop costs time too
  EXPECT_EQ(held.J_safe, straight.J_safe);
  EXPECT_NEAR(cost::hover_power_w(m, cost.energy()), 222, 1e-6);  // hover_power_w of the orchard's vehicle
}

TEST(VehicleMission, ArduCopterStopsAndHoversWhereTheFileHolds) {
  const auto& m = orchard();
  ASSERT_EQ(m.vehicle.autopilot, mission::Autopilot::arducopter);
  auto rows = rows_of(io::to_qgc_wpl(m, sample_path()));
  std::size_t second = 0;
  for (std::size_t i = 0, seen = 0; i < rows.size(); ++i)
    if (rows[i][3] == "16" && i > 0 && ++seen == 2) second = i;
  rows[second][4] = "30";
  const auto v = io::read_vehicle_mission(m, "m.waypoints", text_of(rows));
  const cost::CostModel cost(m);
  ASSERT_TRUE(cost.flies_arducopter());
  const auto held = cost::breakdown_with_stops(m, cost, v.path, {}, v.stop, v.hold_s);
  const std::vector<bool> no_stop(v.path.size(), false);
  const std::vector<double> no_hold(v.path.size(), 0.0);
  const auto passed = cost::breakdown_with_stops(m, cost, v.path, {}, no_stop, no_hold);
  EXPECT_NEAR(passed.flight_time_s, cost.breakdown(v.path).flight_time_s, 1e-9);
  // The hold's 30 s, and the stop's slowing down and speeding up again.
  EXPECT_GT(held.flight_time_s, passed.flight_time_s + 30);
  EXPECT_GT(held.energy_J, passed.energy_J + 30 * cost::hover_power_w(m, cost.energy()) * 0.99);
}

TEST(VehicleMission, ADoJumpIsUnrolledAndBounded) {
  const auto& m = orchard();
  auto rows = rows_of(io::to_qgc_wpl(m, sample_path()));
  const std::size_t land = rows.size() - 1;
  // After the last waypoint, back to the first waypoint (index 3) twice more.
  rows.insert(rows.begin() + static_cast<std::ptrdiff_t>(land), item(177, 3, 2));
  const auto v = io::read_vehicle_mission(m, "m.waypoints", text_of(rows));
  EXPECT_EQ(v.path.size(), 1 + 3 * 3u);  // take-off, then the three waypoints three times
  rows[land][5] = "-1";
  EXPECT_NE(refusal(text_of(rows)).find("line 9, item 7 (DO_JUMP): repeats for ever"), std::string::npos)
      << refusal(text_of(rows));
  rows[land][4] = "40", rows[land][5] = "2";
  EXPECT_NE(refusal(text_of(rows)).find("jumps to item 40, which the file does not have"), std::string::npos);
  rows[land][5] = "1e300";
  EXPECT_NE(refusal(text_of(rows)).find("expected 0 to 32767"), std::string::npos) << refusal(text_of(rows));
  // Nested loops of 30000 each: more points than any flight, refused.
  rows[land] = item(177, 3, 30000);
  rows.insert(rows.begin() + static_cast<std::ptrdiff_t>(land) + 1, item(177, 3, 30000));
  EXPECT_NE(refusal(text_of(rows)).find("refused"), std::string::npos) << refusal(text_of(rows));
}

TEST(VehicleMission, CommandsThatCannotBeScoredAreRefusedByRowAndName) {
  const auto& m = orchard();
  const auto base = rows_of(io::to_qgc_wpl(m, sample_path()));
  const auto with = [&](std::size_t at, std::vector<std::string> row) {
    auto rows = base;
    rows.insert(rows.begin() + static_cast<std::ptrdiff_t>(at), std::move(row));
    return text_of(rows);
  };
  EXPECT_NE(refusal(with(4, item(82, 0, 0, 12.2333, 109.1148, 2))).find("line 6, item 4 (NAV_SPLINE_WAYPOINT)"),
            std::string::npos);
  EXPECT_NE(refusal(with(4, item(20)))
                .find("line 8, item 6 (NAV_WAYPOINT): the vehicle returns to launch and lands at line 6, item 4"),
            std::string::npos)
      << refusal(with(4, item(20)));
  EXPECT_NE(refusal(with(4, item(17))).find("(NAV_LOITER_UNLIM): loiters until told otherwise"), std::string::npos);
  EXPECT_NE(refusal(with(4, item(178, 2, 1))).find("(DO_CHANGE_SPEED): changes the climb or descent speed"),
            std::string::npos);
  EXPECT_NE(refusal(with(4, item(179))).find("(DO_SET_HOME)"), std::string::npos);
  EXPECT_NE(refusal(with(4, item(31337))).find("(command 31337): a command uavplan does not know"), std::string::npos);
  // Camera, ROI, servo and condition items move nothing: read past.
  const auto v = io::read_vehicle_mission(m, "m.waypoints", with(4, item(201, 0, 0, 12.2333, 109.1148, 0)) + "");
  EXPECT_EQ(v.path.size(), 4u);
  auto rows = base;
  for (int c : {206, 183, 115, 2000, 203, 205}) rows.insert(rows.begin() + 3, item(c, 1, 1));
  EXPECT_EQ(io::read_vehicle_mission(m, "m.waypoints", text_of(rows)).path.size(), 4u);
}

TEST(VehicleMission, LandElsewhereFliesThereAndRtlReturnsAtItsAltitude) {
  const auto& m = orchard();
  auto rows = rows_of(io::to_qgc_wpl(m, sample_path()));
  rows.back() = item(21, 0, 0, 12.2333247, 109.1147211, 0);
  const auto v = io::read_vehicle_mission(m, "m.waypoints", text_of(rows));
  ASSERT_EQ(v.path.size(), 5u);
  EXPECT_NEAR(v.path[4].z(), v.path[3].z(), 1e-9);  // at the altitude it was at
  EXPECT_TRUE(v.stop[3]);                           // ArduCopter stops before LAND
  rows.back() = item(20);
  const auto r = io::read_vehicle_mission(m, "m.waypoints", text_of(rows));
  EXPECT_EQ(r.end, io::MissionEnd::return_to_launch);
  // Climb in place to RTL_ALT (15 m: the cone allows it this far out), home, loiter 5 s.
  ASSERT_EQ(r.path.size(), 6u);
  EXPECT_NEAR(r.path[4].z(), 15, 1e-9);
  EXPECT_LT((r.path[4].head<2>() - r.path[3].head<2>()).norm(), 1e-9);
  EXPECT_LT((r.path[5] - Vec3(m.start.x(), m.start.y(), 15)).norm(), 1e-3);
  EXPECT_EQ(r.hold_s[5], 5);
  EXPECT_FALSE(r.notes.empty());
}

TEST(VehicleMission, APlanJumpsByDoJumpIdAndAByteOrderMarkIsNoMatter) {
  const auto& m = orchard();
  auto plan = nlohmann::json::parse(io::to_qgc_plan(m, sample_path()));
  auto& items = plan["mission"]["items"];
  // QGroundControl numbers items by doJumpId: renumber them from 10.
  for (std::size_t i = 0; i < items.size(); ++i) items[i]["doJumpId"] = 10 + i;
  int first_waypoint = -1;
  for (std::size_t i = 0; i < items.size() && first_waypoint < 0; ++i)
    if (items[i]["command"] == 16) first_waypoint = static_cast<int>(10 + i);
  nlohmann::json jump = items[0];
  jump["command"] = 177;
  jump["params"] = {first_waypoint, 1, 0, 0, 0, 0, 0};
  items.insert(items.end() - 1, jump);
  const auto v = io::read_vehicle_mission(m, "m.plan", "\xef\xbb\xbf" + plan.dump(2));
  EXPECT_EQ(v.path.size(), 1 + 3 * 2u);
}

}  // namespace
}  // namespace uavplan
