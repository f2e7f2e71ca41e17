// The readers of what a user hands over: JSON files, numbers in messages,
// the YAML budget. Each case is one way a file can lie or blow up.
#include <gtest/gtest.h>

#include <string>

#include "error_text.hpp"
#include "uavplan/io/json_reader.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/path_file.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"

using namespace uavplan;

using test::error_of;

TEST(NumberText, PrintsTheShortestTextThatReadsBackTheSame) {
  EXPECT_EQ(io::number_text(50000.9), "50000.9");
  EXPECT_EQ(io::number_text(180.0000001), "180.0000001");
  EXPECT_EQ(io::number_text(1e308), "1e+308");
  EXPECT_EQ(io::number_text(0.1), "0.1");
  EXPECT_EQ(io::number_text(-2.5), "-2.5");
  EXPECT_EQ(io::number_text(3), "3");
  EXPECT_EQ(io::number_text(10000), "10000");
  EXPECT_EQ(io::number_text(0.00001), "1e-05");
  EXPECT_EQ(io::number_text(1.0 / 3), "0.3333333333333333");
  EXPECT_EQ(io::number_text(std::nan("")), "nan");
  EXPECT_EQ(io::number_text(-INFINITY), "-inf");
}

TEST(JsonReader, AKeyGivenTwiceIsAnErrorNamingItsPath) {
  const auto e = error_of([] { (void)io::parse_json("r.json", R"({"a": {"b": 1, "b": 2}})"); });
  EXPECT_EQ(e, "r.json: a.b: the key is given twice in one object");
  // The same key in two objects is two keys.
  EXPECT_EQ(io::parse_json("r.json", R"({"a": {"b": 1}, "c": {"b": 2}})")["c"]["b"], 2);
}

TEST(JsonReader, BadSyntaxNamesTheFileAndWhere) {
  const auto e = error_of([] { (void)io::parse_json("r.json", "{\n \"J_total\": NaN}"); });
  EXPECT_EQ(e.rfind("r.json: not valid JSON: parse error at line 2", 0), 0u) << e;
  EXPECT_EQ(e.find("[json.exception"), std::string::npos) << e;
}

TEST(JsonReader, DepthAndSizeAreBounded) {
  std::string deep;
  for (std::size_t i = 0; i <= mission::limits::kMaxJsonDepth + 1; ++i) deep += "{\"a\":";
  deep += "1" + std::string(mission::limits::kMaxJsonDepth + 2, '}');
  EXPECT_NE(error_of([&] { (void)io::parse_json("d.json", deep); }).find("nested more than 64 deep"),
            std::string::npos);
  std::string wide = "[0";
  for (std::size_t i = 0; i < mission::limits::kMaxJsonNodes; ++i) wide += ",0";
  wide += "]";
  EXPECT_NE(error_of([&] { (void)io::parse_json("w.json", wide); }).find("values"), std::string::npos);
}

TEST(JsonReader, AStringFieldOfAnotherTypeIsNamed) {
  const auto j = io::parse_json("p.plan", R"({"fileType": 3})");
  EXPECT_EQ(error_of([&] { (void)io::string_member(j, "fileType", "", "p.plan"); }),
            "p.plan: fileType: expected a string, got number");
  EXPECT_EQ(io::string_member(j, "absent", "x", "p.plan"), "x");
}

TEST(PathFile, AResultJsonWithADuplicateOrMistypedKeyIsRefused) {
  const std::string points = R"("waypoints_enu": [[0, 0, 1], [1, 1, 1]])";
  EXPECT_NE(error_of([&] {
              (void)io::parse_path_with_speeds("r.json", "{" + points + ", " + points + "}");
            }).find("waypoints_enu: the key is given twice"),
            std::string::npos);
  EXPECT_EQ(error_of([&] {
              (void)io::parse_path_with_speeds("r.json", "{" + points + R"(, "speeds_mps": [3], "energy_model": 1})");
            }),
            "r.json: energy_model: expected a string, got number");
  EXPECT_EQ(io::parse_path_with_speeds("r.json", "{" + points + "}").path.size(), 2u);
}

TEST(PathFile, AFirstRowThatNamesTheColumnsIsAHeader) {
  // A spreadsheet's export starts with the column names (issue: refused as
  // "expected 'x,y,z'", which the row was).
  const auto plain = io::parse_path_with_speeds("h.csv", "x,y,z\n2,2,2\n20,2,2\n");
  EXPECT_EQ(plain.path.size(), 2u);
  EXPECT_EQ(plain.path[1], Vec3(20, 2, 2));
  EXPECT_TRUE(plain.speeds.empty());
  for (const char* header : {" X , Y , Z , Speed\n", "# ENU\nx,y,z,speed_mps\r\n", "x y z speed\n"}) {
    const auto timed = io::parse_path_with_speeds("h.csv", std::string(header) + "2,2,2,4\n20,2,2\n");
    EXPECT_EQ(timed.path.size(), 2u) << header;
    EXPECT_EQ(timed.speeds, std::vector<double>{4}) << header;
  }
}

// A European spreadsheet's export: semicolons, decimal commas, a header.
TEST(PathFile, SemicolonsAndDecimalCommasAreASpreadsheetsNumbers) {
  const auto p = io::parse_path_with_speeds("p.csv", "x;y;z;speed\r\n2,5;2;2;3,5\r\n20;2,25;2\r\n");
  ASSERT_EQ(p.path.size(), 2u);
  EXPECT_EQ(p.path[0], Vec3(2.5, 2, 2));
  EXPECT_EQ(p.path[1], Vec3(20, 2.25, 2));
  EXPECT_EQ(p.speeds, std::vector<double>{3.5});
}

TEST(PathFile, ARowThatIsNotNumbersSaysNumbersAreExpected) {
  const std::string expected =
      ": expected numbers x,y,z or x,y,z,speed, or x;y;z with decimal commas (a header row may name them)";
  // Only the first row may be a header; a second one is a bad row.
  EXPECT_EQ(error_of([] { (void)io::parse_path_with_speeds("h.csv", "x,y,z\n2,2,2\nx,y,z\n20,2,2\n"); }),
            "h.csv:3" + expected);
  EXPECT_EQ(error_of([] { (void)io::parse_path_with_speeds("h.csv", "x,y,alt\n2,2,2\n20,2,2\n"); }),
            "h.csv:1" + expected);
  EXPECT_EQ(error_of([] { (void)io::parse_path_with_speeds("h.csv", "2,2,2\n1,2\n"); }), "h.csv:2" + expected);
  EXPECT_EQ(error_of([] { (void)io::parse_path_with_speeds("h.csv", "x,y,z,speed,t\n2,2,2\n"); }),
            "h.csv:1" + expected);
}

TEST(MissionLoader, AYamlTextOverTheNodeBudgetIsRefusedBeforeItIsBuilt) {
  std::string text = "name: big\nlist: [0";
  for (std::size_t i = 0; i < mission::limits::kMaxYamlNodes; ++i) text += ",0";
  text += "]\n";
  const auto e = error_of([&] { (void)mission::load_mission_text(text, "big.yaml"); });
  EXPECT_NE(e.find("big.yaml:2: more than 1000000 YAML values"), std::string::npos) << e;
}

TEST(MissionLoader, NumbersInMessagesAreTheUsersOwn) {
  // 50000.9 m over the 50 km limit was "50000".
  const std::string text =
      "name: wide\nframe: enu\narea: {size_m: [50000.9, 40], height_m: 20}\nstart: {x: 1, y: 1, agl_m: 2}\n"
      "goal: {x: 5, y: 5, agl_m: 2}\n";
  const auto e = error_of([&] { (void)mission::load_mission_text(text, "wide.yaml"); });
  EXPECT_NE(e.find("50000.9"), std::string::npos) << e;
}

TEST(MissionLoader, ComputedHeightsInMessagesAreToTheMillimetre) {
  // The goal's z is the ground (0.1 m) plus agl_m 20.3: 20.400000000000002 in a double, printed whole.
  const std::string text =
      "name: high\nframe: enu\narea: {size_m: [40, 30], height_m: 20}\nterrain: {flat_m: 0.1}\n"
      "start: {x: 1, y: 1, agl_m: 2}\ngoal: {x: 5, y: 5, agl_m: 20.3}\n";
  const auto e = error_of([&] { (void)mission::load_mission_text(text, "high.yaml"); });
  EXPECT_NE(e.find("is at z = 20.4 m, outside"), std::string::npos) << e;
  EXPECT_EQ(io::metres_text(41.959092088488), "41.959");
  EXPECT_EQ(io::metres_text(-0.0001), "0");
  EXPECT_EQ(io::metres_text(2), "2");
}

TEST(MissionLoader, ObstaclesWhollyOutsideTheAreaAreNotedNotRefused) {
  // A tree across the edge is in the field; a tree and a shed 1 km off are not.
  const std::string text =
      "name: far\nframe: enu\narea: {size_m: [40, 30], height_m: 20}\nstart: {x: 2, y: 2, agl_m: 2}\n"
      "goal: {x: 38, y: 28, agl_m: 2}\nobstacles:\n"
      "  - {id: edge, x: 41, y: 15, radius_m: 2, height_m: 5}\n"
      "  - {id: far-tree, x: 1040, y: 15, radius_m: 2, height_m: 5}\n"
      "  - {id: far-shed, polygon_m: [[1000, 0], [1004, 0], [1004, 4], [1000, 4]], height_m: 3}\n";
  const auto m = mission::load_mission_text(text, "far.yaml");
  ASSERT_EQ(m.notes.size(), 1u);
  EXPECT_NE(m.notes[0].find("2 obstacles lie wholly outside the area ('far-tree', 'far-shed')"), std::string::npos)
      << m.notes[0];
  EXPECT_TRUE(mission::load_mission_text(text.substr(0, text.find("  - {id: far-tree")), "near.yaml").notes.empty());
}
