// What the GIS and GCS files say a no-fly zone is: a zone (its own layer,
// folder and style) with the margin the planner keeps, never a building
// 10 km tall kept r_safe away (docs/outputs.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "uavplan/geometry/polygon.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/gis_layers.hpp"
#include "uavplan/mission/mission_loader.hpp"

namespace uavplan {
namespace {

// A shed (a building) and a neighbour's plot (a no-fly zone, margin 2 m)
// beside a straight path, r_safe 0.5 m.
const mission::Mission& field() {
  static const mission::Mission m = mission::load_mission_text(R"(name: zones
frame: enu
area: {size_m: [60, 40], height_m: 20, origin: {lat: 50.08, lon: 8.24}}
start: {x: 5, y: 20, agl_m: 2}
goal: {x: 55, y: 20, agl_m: 2}
obstacles:
  - {id: shed, polygon_m: [[10, 30], [14, 30], [14, 34], [10, 34]], height_m: 3}
no_fly:
  - {id: plot, polygon_m: [[25, 28], [35, 28], [35, 36], [25, 36]], margin_m: 2}
vehicle: {safety_radius_m: 0.5}
)",
                                                               "zones.yaml");
  return m;
}

Path straight() { return {field().start, 0.5 * (field().start + field().goal), field().goal}; }

nlohmann::json layer(const std::string& name) {
  for (const auto& f : io::to_geojson_layers(field(), straight()))
    if (f.name == name) return nlohmann::json::parse(f.text);
  ADD_FAILURE() << "no " << name;
  return {};
}

TEST(GisOutputs, ANoFlyZoneIsItsOwnGeoJsonLayerWithItsMargin) {
  const auto zones = layer("mission-no-fly.geojson");
  ASSERT_EQ(zones["features"].size(), 1u);
  const auto& p = zones["features"][0]["properties"];
  EXPECT_EQ(p["name"], "plot");
  EXPECT_EQ(p["kind"], "no-fly zone");
  EXPECT_DOUBLE_EQ(p["margin_m"].get<double>(), 2.0);
  EXPECT_FALSE(p.contains("height_m") || p.contains("top_amsl_m")) << p.dump();
  const auto buildings = layer("mission-buildings.geojson");
  ASSERT_EQ(buildings["features"].size(), 1u) << "the zone among the buildings";
  EXPECT_EQ(buildings["features"][0]["properties"]["name"], "shed");
  EXPECT_EQ(buildings["features"][0]["properties"]["kind"], "building");
}

TEST(GisOutputs, TheKmlHasAFolderOfNoFlyZonesOnTheGroundWithTheirMargin) {
  const std::string kml = io::to_kml(field(), straight());
  const auto folder = kml.find("<Folder><name>No-fly zones</name>");
  ASSERT_NE(folder, std::string::npos) << kml;
  const std::string zones = kml.substr(folder, kml.find("</Folder>", folder) - folder);
  EXPECT_NE(zones.find("<name>plot</name>"), std::string::npos);
  EXPECT_NE(zones.find("kept 2 m away (margin_m)"), std::string::npos) << zones;
  EXPECT_NE(zones.find("#no-fly"), std::string::npos) << zones;
  EXPECT_EQ(zones.find("<extrude>"), std::string::npos) << "a zone extruded: it has no top";
  EXPECT_EQ(kml.find("10000."), std::string::npos) << "a zone drawn 10 km tall";
  const auto buildings = kml.find("<Folder><name>buildings</name>");
  ASSERT_NE(buildings, std::string::npos);
  EXPECT_EQ(kml.substr(buildings, kml.find("</Folder>", buildings) - buildings).find("plot"), std::string::npos)
      << "the zone among the buildings";
  // Its margin beside the trees': the outline 2 m out.
  EXPECT_NE(kml.find("<name>plot margin</name>"), std::string::npos);
}

TEST(GisOutputs, TheGeofenceExcludesTheZoneAtItsPolygon) {
  const auto plan = nlohmann::json::parse(io::to_qgc_plan(field(), straight()));
  const auto& geo = *field().geo;
  const auto corner = geo.to_geodetic({25, 28, 0});
  bool found = false;
  for (const auto& p : plan["geoFence"]["polygons"]) {
    if (p["inclusion"].get<bool>()) continue;
    for (const auto& v : p["polygon"])
      found = found || (std::abs(v[0].get<double>() - corner.lat_deg) < 1e-9 &&
                        std::abs(v[1].get<double>() - corner.lon_deg) < 1e-9);
  }
  EXPECT_TRUE(found) << "no exclusion polygon at the zone's corner: " << plan["geoFence"].dump();
}

TEST(WidenedOutline, EveryPointIsTheDistanceAwayFromTheFootprint) {
  const geometry::Polygon square{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  const auto ring = geometry::widened_outline(square, 2.0);
  ASSERT_GT(ring.size(), 8u);
  for (const Vec2& v : ring) EXPECT_NEAR(geometry::distance_outside(square, v), 2.0, 1e-9) << v.transpose();
}

}  // namespace
}  // namespace uavplan
