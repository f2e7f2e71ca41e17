// mission-file.md: one test per validation rule, and what the message says.
#include <gtest/gtest.h>

#include <cmath>

#include <fstream>
#include <regex>

#include "uavplan/mission/mission_loader.hpp"

using namespace uavplan;

namespace {

const std::string kEnu = R"(name: t
frame: enu
area: {size_m: [40.0, 30.0], ref_alt_m: 0.0, height_m: 20.0}
terrain: {flat_m: 0.0}
start: {x: 2.0, y: 2.0, agl_m: 2.0}
goal: {x: 38.0, y: 28.0, agl_m: 2.0}
obstacles:
  - {id: a, x: 12.0, y: 10.0, radius_m: 2.0, height_m: 6.0}
)";

const std::string kGeodetic = R"(frame: geodetic
area:
  corners: [[12.233106, 109.114506], [12.233563, 109.115220]]
  height_m: 30.0
start: {lat: 12.233194, lon: 109.114557, agl_m: 2.0}
goal: {lat: 12.233411, lon: 109.115187, agl_m: 2.0}
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// Loads and expects a MissionError whose message has every fragment.
void expect_error(const std::string& yaml, std::initializer_list<const char*> fragments) {
  try {
    mission::load_mission_text(yaml, "m.yaml");
    ADD_FAILURE() << "loaded, but expected an error with: " << *fragments.begin();
  } catch (const mission::MissionError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("m.yaml", 0), 0u) << "does not name the file: " << msg;
    for (const char* f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

}  // namespace

TEST(MissionLoader, LoadsAnEnuMissionWithDefaults) {
  const auto m = mission::load_mission_text(kEnu, "m.yaml");
  EXPECT_EQ(m.world.area.x_max_m, 40.0);
  EXPECT_EQ(m.start, Vec3(2, 2, 2));
  EXPECT_EQ(m.world.obstacles.at(0).id, "a");
  EXPECT_EQ(m.planner.algorithm, "gepso");
  EXPECT_EQ(m.planner.waypoints, 0);  // auto: from the map (reference_routes.hpp)
  EXPECT_EQ(m.vehicle.energy.e_max_j, 277000);
  EXPECT_EQ(m.weights.energy, 1000);
  EXPECT_FALSE(m.geo.has_value());
}

TEST(MissionLoader, LoadsTheOrchardExample) {
  const auto m = mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml");
  EXPECT_EQ(m.world.obstacles.size(), 29u);
  EXPECT_TRUE(m.geo.has_value());
  EXPECT_EQ(m.planner.particles, 100);
}

TEST(MissionLoader, UnknownKeyNamesItsPath) {
  expect_error(replace(kEnu, "radius_m: 2.0", "radius_m: 2.0, colour: red"), {"obstacles[0].colour", "unknown key"});
  expect_error(kEnu + "planner: {algoritm: gepso}\n", {"planner.algoritm", "unknown key"});
}

TEST(MissionLoader, RequiredKeysMustBePresent) {
  expect_error(replace(kEnu, "start: {x: 2.0, y: 2.0, agl_m: 2.0}\n", ""), {"start", "is required"});
}

TEST(MissionLoader, CornersThatDoNotSpanAnArea) {
  expect_error(replace(kGeodetic, "[12.233563, 109.115220]", "[12.233106, 109.115220]"), {"area.corners", "span"});
  expect_error(replace(kGeodetic, "[[12.233106, 109.114506], [12.233563, 109.115220]]", "[[12.2, 109.1]]"),
               {"area.corners", "2 opposite corners, or 3 or more"});
}

TEST(MissionLoader, StartOrGoalOutsideTheArea) {
  expect_error(replace(kEnu, "x: 2.0, y: 2.0", "x: 45.0, y: 2.0"), {"start", "outside the area"});
  expect_error(replace(kEnu, "x: 38.0, y: 28.0, agl_m: 2.0", "x: 38.0, y: 28.0, agl_m: 25.0"), {"goal", "outside"});
}

TEST(MissionLoader, StartOrGoalBelowTheTerrain) {
  expect_error(replace(kEnu, "x: 38.0, y: 28.0, agl_m: 2.0", "x: 38.0, y: 28.0, agl_m: -1.0"),
               {"goal.agl_m", "below the terrain"});
  expect_error(replace(kEnu, "x: 2.0, y: 2.0, agl_m: 2.0", "x: 2.0, y: 2.0, agl_m: 0"), {"start.agl_m", "on or below"});
}

TEST(MissionLoader, StartInsideAnObstacle) {
  expect_error(replace(kEnu, "x: 2.0, y: 2.0", "x: 13.0, y: 11.0"),
               {"start", "inside the safety circle of obstacle 'a'"});
  // Above the top it is fine.
  EXPECT_NO_THROW(mission::load_mission_text(
      replace(kEnu, "x: 2.0, y: 2.0, agl_m: 2.0", "x: 13.0, y: 11.0, agl_m: 7.0") + "altitude_band_m: [0.5, 8]\n",
      "m.yaml"));
}

// A start or goal outside the band is refused at load, at its agl_m's line
// (issue 31: it planned, then failed within_band without naming the key).
TEST(MissionLoader, StartAndGoalHeightsAgainstTheBand) {
  expect_error(kEnu + "altitude_band_m: [3.0, 6.0]\n",
               {"m.yaml:5: start.agl_m: is 2 m above the terrain, outside altitude_band_m [3, 6]"});
  expect_error(replace(kEnu, "x: 38.0, y: 28.0, agl_m: 2.0", "x: 38.0, y: 28.0, agl_m: 5.0"),
               {"goal.agl_m", "is 5 m above the terrain, outside altitude_band_m [0.5, 4]", "the flight ends there"});
  // On the band's edge is within it, as within_band counts it.
  EXPECT_NO_THROW(mission::load_mission_text(kEnu + "altitude_band_m: [2.0, 4.0]\n", "m.yaml"));
}

TEST(MissionLoader, NegativeOrNonFiniteNumbers) {
  expect_error(replace(kEnu, "radius_m: 2.0", "radius_m: -2.0"), {"obstacles[0].radius_m", "positive"});
  expect_error(kEnu + "weights: {safe: -1}\n", {"weights.safe", "expected 0 to"});
  expect_error(kEnu + "vehicle: {cruise_speed_mps: .nan}\n", {"vehicle.cruise_speed_mps", "finite"});
  expect_error(kEnu + "vehicle: {energy: {e_max_j: .inf}}\n", {"vehicle.energy.e_max_j", "finite"});
  expect_error(replace(kEnu, "height_m: 6.0", "height_m: tall"), {"obstacles[0].height_m", "expected a number"});
}

TEST(MissionLoader, WaypointsOutsideOneToTheirLimit) {
  expect_error(kEnu + "planner: {waypoints: 0}\n", {"planner.waypoints", "1..500"});
  expect_error(kEnu + "planner: {waypoints: 501}\n", {"planner.waypoints", "1..500"});
  expect_error(kEnu + "planner: {waypoints: 2.5}\n", {"planner.waypoints", "integer"});
  EXPECT_EQ(mission::load_mission_text(kEnu + "planner: {waypoints: 500}\n", "m.yaml").planner.waypoints, 500);
}

TEST(MissionLoader, ParticlesOutsideTwoToTenThousand) {
  expect_error(kEnu + "planner: {particles: 1}\n", {"planner.particles", "2..10000"});
  expect_error(kEnu + "planner: {particles: 10001}\n", {"planner.particles", "2..10000"});
}

TEST(MissionLoader, ObstacleIdUsedTwice) {
  expect_error(kEnu + "  - {id: a, x: 30.0, y: 10.0, radius_m: 1.0, height_m: 6.0}\n",
               {"obstacles[1].id", "used twice"});
}

TEST(MissionLoader, UnknownAlgorithm) {
  expect_error(kEnu + "planner: {algorithm: simplex}\n", {"planner.algorithm", "gepso", "simplex"});
}

TEST(MissionLoader, TerrainGridMissingMalformedOrTooSmall) {
  const std::string dir = testing::TempDir();
  expect_error(replace(kEnu, "terrain: {flat_m: 0.0}", "terrain: {grid: /nonexistent/t.asc}"),
               {"terrain.grid", "no such regular file"});
  std::ofstream(dir + "bad.asc") << "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 50\n1\n";
  expect_error(replace(kEnu, "terrain: {flat_m: 0.0}", "terrain: {grid: " + dir + "bad.asc}"),
               {"terrain.grid", "fewer"});
  std::ofstream(dir + "small.asc") << "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 10\n1 1\n1 1\n";
  expect_error(replace(kEnu, "terrain: {flat_m: 0.0}", "terrain: {grid: " + dir + "small.asc}"),
               {"terrain.grid", "must cover"});
  std::ofstream(dir + "ok.asc") << "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 40\n1 1\n1 1\n";
  EXPECT_NO_THROW(mission::load_mission_text(
      replace(kEnu, "terrain: {flat_m: 0.0}", "terrain: {grid: " + dir + "ok.asc}"), "m.yaml"));
}

TEST(MissionLoader, BadAltitudeBandAndMigrants) {
  expect_error(kEnu + "altitude_band_m: [4.0, 0.5]\n", {"altitude_band_m", "z_min < z_max"});
  expect_error(kEnu + "planner: {particles: 4, migration: {migrants: 4}}\n", {"planner.migration.migrants"});
}

TEST(MissionLoader, NotYamlAtAll) {
  expect_error("area: [unclosed\n", {"not valid YAML"});
  expect_error("- just\n- a list\n", {"expected a mapping"});
}

// Issue 9: what used to be accepted silently.
TEST(MissionLoader, DuplicateKeysAreErrors) {
  expect_error(kEnu + "start: {x: 3.0, y: 3.0, agl_m: 2.0}\n", {"start", "given twice"});
  expect_error(replace(kEnu, "radius_m: 2.0,", "radius_m: 2.0, radius_m: -5,"), {"radius_m", "given twice"});
}

TEST(MissionLoader, OnlyOneYamlDocument) {
  expect_error(kEnu + "---\nname: second\n", {"exactly one YAML document", "2"});
}

TEST(MissionLoader, CollinearOrSelfIntersectingCornersAreErrors) {
  expect_error(replace(kGeodetic, "[[12.233106, 109.114506], [12.233563, 109.115220]]",
                       "[[12.2331, 109.1145], [12.2332, 109.1146], [12.2333, 109.1147], [12.2334, 109.1148]]"),
               {"area.corners", "collinear"});
  expect_error(replace(kEnu, "size_m: [40.0, 30.0]", "polygon_m: [[0, 0], [40, 30], [40, 0], [0, 30]]"),
               {"area.polygon_m", "intersects itself"});
}

TEST(MissionLoader, StartBelowTheBoxFloorIsAnError) {
  expect_error(replace(kEnu, "terrain: {flat_m: 0.0}", "terrain: {flat_m: -5.0}"), {"start", "altitude range"});
}

TEST(MissionLoader, NumbersOutsideTheirPhysicalRange) {
  expect_error(replace(kEnu, "height_m: 6.0}", "height_m: 1e308}"), {"obstacles[0].height_m", "10000"});
  expect_error(replace(kEnu, "height_m: 20.0}", "height_m: 9223372036854775808}"), {"area.height_m", "10000"});
  expect_error(replace(kEnu, "size_m: [40.0, 30.0]", "size_m: [1e308, 30.0]"), {"area.size_m", "50 km"});
  expect_error(kEnu + "vehicle: {cruise_speed_mps: 1e-300}\n", {"vehicle.cruise_speed_mps", "0.1 to 50"});
  expect_error(kEnu + "vehicle: {energy: {model: paper, dt_s: 1e308}}\n", {"vehicle.energy.dt_s", "0.001 to 10"});
  expect_error(kEnu + "vehicle: {energy: {model: paper, dt_s: 1e-7}}\n", {"vehicle.energy.dt_s"});
  expect_error(kEnu + "planner: {deadline_s: 1e10}\n", {"planner.deadline_s", "86400"});
  expect_error(replace(kEnu, "ref_alt_m: 0.0", "ref_alt_m: 1e308"), {"area.ref_alt_m"});
  expect_error(replace(kEnu, "flat_m: 0.0", "flat_m: -1e308"), {"terrain.flat_m"});
}

TEST(MissionLoader, SwarmMemoryIsBoundedBeforeAllocation) {
  expect_error(kEnu + "planner: {islands: 256, particles: 10000, waypoints: 64}\n", {"planner", "MiB"});
}

TEST(MissionLoader, LongValuesAreCutInMessages) {
  const std::string huge(100000, '7');
  try {
    mission::load_mission_text(kEnu + "weights: {safe: " + huge + "x}\n", "m.yaml");
    FAIL() << "loaded";
  } catch (const mission::MissionError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u) << e.what();
  }
}

TEST(MissionLoader, NonRegularFilesAreRefused) {
  for (const char* path : {"/dev/zero", "/dev/null", "/"}) {
    try {
      mission::load_mission_file(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const mission::MissionError& e) {
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
  }
}

TEST(MissionLoader, APolygonFieldIsItsPolygonWithItsBoundingBox) {
  const auto m = mission::load_mission_text(
      replace(kEnu, "size_m: [40.0, 30.0]", "polygon_m: [[0, 0], [40, 0], [40, 30], [10, 30], [0, 20]]"), "m.yaml");
  ASSERT_TRUE(m.world.area.is_polygon());
  EXPECT_EQ(m.world.area.x_max_m, 40.0);
  EXPECT_EQ(m.world.area.y_max_m, 30.0);
  EXPECT_FALSE(m.world.area.contains_xy(2, 28));  // beyond the cut corner
  EXPECT_TRUE(m.world.area.contains_xy(20, 20));
  // The start (2, 2) lies outside this one.
  expect_error(replace(kEnu, "size_m: [40.0, 30.0]", "polygon_m: [[5, 0], [40, 0], [40, 30], [0, 30], [0, 5]]"),
               {"start", "outside the area polygon"});
}

TEST(MissionLoader, GeodeticErrorsSayLatLon) {
  expect_error(replace(kGeodetic, "start: {lat: 12.233194", "start: {lat: 12.2336"), {"start", "lat 12.2336"});
}

TEST(MissionLoader, AnEnuMissionMayNameItsOrigin) {
  const auto m = mission::load_mission_text(
      replace(kEnu, "ref_alt_m: 0.0,", "origin: {lat: 12.2331, lon: 109.1145}, ref_alt_m: 0.0,"), "m.yaml");
  ASSERT_TRUE(m.geo.has_value());
  EXPECT_EQ(m.frame, mission::Frame::enu);
  EXPECT_NEAR(m.geo->origin_lat_deg(), 12.2331, 1e-12);
}

// mission-file.md: the energy models' keys, the speed limits and the wind.
TEST(MissionLoader, TheMomentumModelIsTheDefaultWithItsKeys) {
  const auto m = mission::load_mission_text(kEnu, "m.yaml");
  EXPECT_EQ(m.vehicle.energy.model, mission::EnergyModelKind::momentum);
  EXPECT_EQ(m.vehicle.energy.momentum.mass_kg, 1.5);
  EXPECT_EQ(m.vehicle.accel_max_mps2, 2.5);
  EXPECT_FALSE(m.vehicle.speed_range.has_value());
  const auto custom = mission::load_mission_text(
      kEnu +
          "vehicle:\n  speed_range_mps: [2, 12]\n  accel_max_mps2: 3\n  climb_max_mps: 2\n  descent_max_mps: 1\n"
          "  airspeed_max_mps: 14\n  energy: {model: momentum, mass_kg: 2.0, rotors: 6, rotor_radius_m: 0.15,\n"
          "    drag_area_m2: 0.05, profile_power_w: 70, tip_speed_mps: 65, induced_factor: 1.2, efficiency: 0.7,\n"
          "    avionics_w: 5, air_density: 1.1, reserve: 0.3, e_max_j: 300000}\n"
          "wind: {speed_mps: 4, from_deg: 270}\n",
      "m.yaml");
  EXPECT_EQ(custom.vehicle.speed_range->min_mps, 2);
  EXPECT_EQ(custom.vehicle.speed_range->max_mps, 12);
  EXPECT_EQ(custom.vehicle.energy.momentum.rotors, 6);
  EXPECT_EQ(*custom.vehicle.energy.momentum.efficiency, 0.7);
  EXPECT_EQ(custom.vehicle.energy.reserve, 0.3);
  EXPECT_NEAR(custom.wind.velocity().x(), 4, 1e-12);  // from the west: blows east
}

TEST(MissionLoader, PaperKeysWithoutAModelNameTheFix) {
  expect_error(kEnu + "vehicle: {energy: {p_hover_w: 222, alpha: 0.2}}\n",
               {"vehicle.energy.", "paper energy model", "model: paper"});
  expect_error(kEnu + "vehicle: {energy: {model: momentum, beta: 2}}\n",
               {"vehicle.energy.beta", "not of model: momentum"});
  expect_error(kEnu + "vehicle: {energy: {model: paper, mass_kg: 2}}\n",
               {"vehicle.energy.mass_kg", "not of model: paper"});
  const auto paper = mission::load_mission_text(kEnu + "vehicle: {energy: {model: paper, p_hover_w: 200}}\n", "m.yaml");
  EXPECT_EQ(paper.vehicle.energy.model, mission::EnergyModelKind::paper);
  EXPECT_EQ(paper.vehicle.energy.p_hover_w, 200);
}

TEST(MissionLoader, EveryMomentumRuleOfTheMissionFile) {
  const auto bad = [&](const std::string& vehicle, std::initializer_list<const char*> fragments) {
    expect_error(kEnu + vehicle, fragments);
  };
  bad("vehicle: {energy: {model: paper}}\nwind: {speed_mps: 0, from_deg: 0}\n", {"wind", "momentum"});
  bad("vehicle: {speed_range_mps: [1, 10], energy: {model: paper}}\n", {"vehicle.speed_range_mps", "momentum"});
  bad("vehicle: {energy: {hover_power_w: 222, efficiency: 0.7}}\n", {"vehicle.energy", "not both"});
  bad("vehicle: {speed_range_mps: [1, 20]}\n", {"vehicle.speed_range_mps", "airspeed_max_mps"});
  bad("vehicle: {speed_range_mps: [8, 4]}\n", {"vehicle.speed_range_mps", "v_min <= v_max"});
  bad("vehicle: {speed_range_mps: [0, 4]}\n", {"vehicle.speed_range_mps"});
  bad("vehicle: {accel_max_mps2: 9.81}\n", {"vehicle.accel_max_mps2", "9.81"});
  bad("vehicle: {accel_max_mps2: 0}\n", {"vehicle.accel_max_mps2"});
  for (const char* key : {"cruise_speed_mps", "climb_max_mps", "descent_max_mps", "airspeed_max_mps"})
    bad(std::string("vehicle: {") + key + ": 0}\n", {key});
  for (const char* key : {"mass_kg", "rotor_radius_m", "tip_speed_mps", "air_density", "e_max_j"})
    bad(std::string("vehicle: {energy: {") + key + ": 0}}\n", {key});
  bad("vehicle: {energy: {rotors: 2.5}}\n", {"vehicle.energy.rotors", "integer"});
  bad("vehicle: {energy: {rotors: 0}}\n", {"vehicle.energy.rotors"});
  bad("vehicle: {energy: {reserve: 1}}\n", {"vehicle.energy.reserve", "[0, 1)"});
  bad("vehicle: {energy: {reserve: -0.1}}\n", {"vehicle.energy.reserve"});
  bad("wind: {speed_mps: 3, from_deg: 361}\n", {"wind.from_deg"});
  bad("wind: {speed_mps: -1}\n", {"wind.speed_mps"});
  bad("vehicle: {energy: {efficiency: 1.2}}\n", {"vehicle.energy.efficiency", "(0, 1]"});
  // eta derived from a hover power below what these rotors need: above 1.
  bad("vehicle: {energy: {hover_power_w: 100}}\n", {"vehicle.energy", "efficiency", "outside (0, 1]"});
  bad("vehicle: {energy: {model: rotorcraft}}\n", {"vehicle.energy.model", "momentum", "paper"});
}

TEST(MissionLoader, APositionOnTheFarSideOfTheEarthDoesNotFoldOntoTheField) {
  // Issue 18: the tangent plane maps the antipode next to the origin.
  expect_error(
      replace(kGeodetic, "start: {lat: 12.233194, lon: 109.114557", "start: {lat: -12.233194, lon: -70.885443"),
      {"start", "km from the area's south-west corner"});
  expect_error(replace(kGeodetic, "start: {lat: 12.233194, lon: 109.114557", "start: {lat: -12.1, lon: -76.9"),
               {"start", "km from the area"});  // Peru
}

TEST(MissionLoader, AFieldAcrossThe180thMeridianWithTwoCorners) {
  const std::string text = R"(frame: geodetic
area:
  corners: [[-16.5001, 179.9995], [-16.4995, -179.9995]]
  height_m: 30.0
start: {lat: -16.4999, lon: 179.9997, agl_m: 2.0}
goal: {lat: -16.4997, lon: -179.9997, agl_m: 2.0}
)";
  const auto m = mission::load_mission_text(text, "m.yaml");
  EXPECT_NEAR(m.world.area.x_max_m, 0.001 * 111320 * std::cos(16.5 * M_PI / 180), 1.0);  // about 107 m
  EXPECT_GT(m.goal.x(), m.start.x());
}

TEST(MissionLoader, TextWithControlCharactersIsRefused) {
  expect_error(kGeodetic + "name: \"ok\\e[2K all checks passed\"\n", {"name", "control character", "\\x1b"});
}

// Every error says what kind it is and which key it is about, so that a
// service maps it to its code without reading the text; a rule that spans
// keys is said at the line of the key it refuses, also when that key is
// not given (then at its mapping).
TEST(MissionLoader, ErrorsNameTheirKindKeyAndLine) {
  const auto error_of = [](const std::string& yaml) {
    try {
      mission::load_mission_text(yaml, "m.yaml");
    } catch (const mission::MissionError& e) {
      return e;
    }
    ADD_FAILURE() << "loaded";
    return mission::MissionError("none");
  };
  const auto inside = error_of(replace(kEnu, "x: 2.0, y: 2.0", "x: 13.0, y: 11.0"));
  EXPECT_EQ(inside.kind(), ErrorKind::start_occupied);
  EXPECT_EQ(inside.key(), "start");
  EXPECT_EQ(error_of(replace(kEnu, "x: 38.0, y: 28.0", "x: 45.0, y: 28.0")).kind(), ErrorKind::goal_outside);
  EXPECT_EQ(error_of(replace(kEnu, "x: 2.0, y: 2.0, agl_m: 2.0", "x: 2.0, y: 2.0, agl_m: 0")).kind(),
            ErrorKind::start_occupied);
  const auto unknown = error_of(kEnu + "planner: {algoritm: gepso}\n");
  EXPECT_EQ(unknown.kind(), ErrorKind::invalid_input);
  EXPECT_EQ(unknown.key(), "planner.algoritm");
  // migrants (2 by default) not fewer than 2 particles: at planner's line, 9.
  const auto migrants = error_of(kEnu + "planner: {particles: 2}\n");
  EXPECT_EQ(migrants.key(), "planner.migration.migrants");
  EXPECT_EQ(std::string(migrants.what()).rfind("m.yaml:9: planner.migration.migrants: ", 0), 0u) << migrants.what();
  const auto band = error_of(kEnu + "altitude_band_m: [4.0, 0.5]\n");
  EXPECT_EQ(std::string(band.what()).rfind("m.yaml:9: altitude_band_m: ", 0), 0u) << band.what();
}
