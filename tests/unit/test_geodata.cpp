// Field data as GIS tools write it (issue 28): multi-part features, polygons
// (buildings), GeoPackage side tables, DEM units, scales and pixel cover.
// The fixtures are written with GDAL's own API, as QGIS or gdal_translate
// would write them.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "error_text.hpp"
#include "uavplan/geodata/geodata.hpp"

namespace uavplan {
namespace {

namespace fs = std::filesystem;

constexpr double kLat = 12.2331, kLon = 109.1145;  // the area's south-west corner

class Geodata : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("uavplan-geodata-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    GDALAllRegister();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // lon, lat of a point x m east and y m north of the corner.
  static std::string lonlat(double x, double y) {
    char text[64];
    std::snprintf(text, sizeof text, "%.9f, %.9f", kLon + x / (111320 * std::cos(kLat * M_PI / 180)),
                  kLat + y / 110574);
    return text;
  }
  // A GeoTIFF DEM in UTM 49N over the area, `pixel` m cells, its raw
  // values `raw` everywhere, of type `type`, with the given unit, scale
  // and offset (none when empty / NaN).
  std::string dem(const std::string& name, double pixel, double raw, GDALDataType type, const std::string& unit,
                  double scale = NAN, double offset = NAN, double x_cover = 120, double y_cover = 90) {
    OGRSpatialReference utm, wgs;
    utm.importFromEPSG(32649);
    wgs.importFromEPSG(4326);
    wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> t(OGRCreateCoordinateTransformation(&wgs, &utm));
    double x = kLon, y = kLat;
    t->Transform(1, &x, &y);
    // 10 m south-west of the corner, x_cover by y_cover metres.
    const int cols = static_cast<int>(std::ceil(x_cover / pixel)), rows = static_cast<int>(std::ceil(y_cover / pixel));
    const std::string path = (dir_ / name).string();
    GDALDataset* ds =
        GetGDALDriverManager()->GetDriverByName("GTiff")->Create(path.c_str(), cols, rows, 1, type, nullptr);
    double gt[6] = {x - 10, pixel, 0, y - 10 + rows * pixel, 0, -pixel};
    ds->SetGeoTransform(gt);
    ds->SetSpatialRef(&utm);
    GDALRasterBand* band = ds->GetRasterBand(1);
    std::vector<double> values(static_cast<std::size_t>(cols) * rows, raw);
    EXPECT_EQ(band->RasterIO(GF_Write, 0, 0, cols, rows, values.data(), cols, rows, GDT_Float64, 0, 0), CE_None);
    if (!unit.empty()) band->SetUnitType(unit.c_str());
    if (!std::isnan(scale)) band->SetScale(scale);
    if (!std::isnan(offset)) band->SetOffset(offset);
    GDALClose(ds);
    return path;
  }

  const geodesy::LocalFrame frame_{kLat, kLon, 0};
  fs::path dir_;
};

world::Area box(double w, double d) {
  world::Area a;
  a.x_max_m = w;
  a.y_max_m = d;
  a.height_m = 30;
  return a;
}

TEST_F(Geodata, EachPartOfAMultiPartFeatureIsAnObstacleAndAPolygonIsABuilding) {
  std::string trees;
  for (int i = 0; i < 6; ++i) trees += std::string(i ? ", " : "") + "[" + lonlat(10 + 4 * i, 10 + 2 * i) + "]";
  const auto ring = [](std::initializer_list<std::pair<double, double>> xy) {
    std::string out = "[[";
    bool first = true;
    for (const auto& [x, y] : xy) out += std::string(first ? "" : ", ") + "[" + lonlat(x, y) + "]", first = false;
    return out + "]]";
  };
  const std::string file = write("field.geojson",
                                 R"({"type": "FeatureCollection", "features": [
  {"type": "Feature", "properties": {"id": "row-1", "radius_m": 1.2}, "geometry": {"type": "MultiPoint", "coordinates": [)" +
                                     trees + R"(]}},
  {"type": "Feature", "properties": {"id": "barn", "height_m": 5}, "geometry": {"type": "Polygon", "coordinates": )" +
                                     ring({{40, 15}, {52, 15}, {52, 30}, {40, 30}, {40, 15}}) + R"(}},
  {"type": "Feature", "properties": {"id": "sheds"}, "geometry": {"type": "MultiPolygon", "coordinates": [)" +
                                     ring({{5, 40}, {8, 40}, {8, 43}, {5, 40}}) + ", " +
                                     ring({{60, 5}, {63, 5}, {63, 9}, {60, 9}, {60, 5}}) + R"(]}}]})");
  geodata::ObstacleSource source;
  source.file = file;
  source.height_m = 6;
  const auto read = geodata::read_obstacles(source, frame_, 1000);
  ASSERT_EQ(read.cylinders.size(), 6u);  // not one tree at their centroid
  EXPECT_EQ(read.cylinders[0].id, "row-1 (part 1)");
  EXPECT_EQ(read.cylinders[5].id, "row-1 (part 6)");
  EXPECT_NEAR(read.cylinders[5].center.x(), 30, 0.05);
  EXPECT_NEAR(read.cylinders[5].center.y(), 20, 0.05);
  EXPECT_EQ(read.cylinders[0].radius, 1.2);
  ASSERT_EQ(read.prisms.size(), 3u);
  EXPECT_EQ(read.prisms[0].id, "barn");
  EXPECT_EQ(read.prisms[0].height, 5);
  ASSERT_EQ(read.prisms[0].footprint.size(), 4u);  // the closing vertex dropped
  EXPECT_GT(geometry::twice_signed_area(read.prisms[0].footprint), 0);
  EXPECT_NEAR(geometry::twice_signed_area(read.prisms[0].footprint), 2 * 12 * 15, 0.5);
  EXPECT_EQ(read.prisms[1].id, "sheds (part 1)");
  EXPECT_EQ(read.prisms[2].height, 6);  // the source's default
}

TEST_F(Geodata, AKmlMultiGeometryIsTakenApartAndALineIsRefused) {
  const std::string kml =
      write("field.kml",
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">"
            "<Document><Placemark><name>clump</name><MultiGeometry><Point><coordinates>" +
                lonlat(10, 10) + "</coordinates></Point><Point><coordinates>" + lonlat(14, 10) +
                "</coordinates></Point><Polygon><outerBoundaryIs><LinearRing><coordinates>" + lonlat(30, 30) + " " +
                lonlat(36, 30) + " " + lonlat(36, 34) + " " + lonlat(30, 30) +
                "</coordinates></LinearRing></outerBoundaryIs></Polygon></MultiGeometry>"
                "</Placemark></Document></kml>\n");
  geodata::ObstacleSource source;
  source.file = kml;
  source.radius_m = 1;
  source.height_m = 4;
  const auto read = geodata::read_obstacles(source, frame_, 1000);
  EXPECT_EQ(read.cylinders.size(), 2u);
  EXPECT_EQ(read.prisms.size(), 1u);
  const std::string line = write(
      "hedge.geojson", R"({"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[)" +
                           lonlat(1, 1) + "], [" + lonlat(9, 9) + "]]}}");
  source.file = line;
  try {
    (void)geodata::read_obstacles(source, frame_, 1000);
    FAIL() << "a line was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("hedge.geojson: layer hedge, feature 0: is a line"), std::string::npos)
        << e.what();
  }
}

TEST_F(Geodata, AGeoPackageWithQgisStylesReadsItsLayerAndNotTheTable) {
  const std::string path = (dir_ / "trees.gpkg").string();
  GDALDataset* ds =
      GetGDALDriverManager()->GetDriverByName("GPKG")->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
  OGRSpatialReference wgs;
  wgs.importFromEPSG(4326);
  OGRLayer* trees = ds->CreateLayer("trees", &wgs, wkbPoint, nullptr);
  OGRFieldDefn radius("radius_m", OFTReal);
  trees->CreateField(&radius);
  OGRFeature f(trees->GetLayerDefn());
  f.SetField("radius_m", 1.5);
  OGRPoint p(kLon + 0.0001, kLat + 0.0001);
  f.SetGeometry(&p);
  ASSERT_EQ(trees->CreateFeature(&f), OGRERR_NONE);
  // QGIS saves a project's styles in the GeoPackage as a table of its own.
  OGRLayer* styles = ds->CreateLayer("layer_styles", nullptr, wkbNone, nullptr);
  OGRFieldDefn qml("styleQML", OFTString);
  styles->CreateField(&qml);
  OGRFeature s(styles->GetLayerDefn());
  s.SetField("styleQML", "<qgis/>");
  ASSERT_EQ(styles->CreateFeature(&s), OGRERR_NONE);
  GDALClose(ds);
  geodata::ObstacleSource source;
  source.file = path;
  source.height_m = 5;
  const auto read = geodata::read_obstacles(source, frame_, 1000);
  ASSERT_EQ(read.cylinders.size(), 1u);
  EXPECT_EQ(read.cylinders[0].radius, 1.5);
}

TEST_F(Geodata, ADemIsReadInItsUnitWithItsScaleAndOffset) {
  const auto a = box(77, 50);
  const auto z = [&](const std::string& file) { return geodata::read_dem(file, frame_, a, 100000).z.front(); };
  EXPECT_NEAR(z(dem("metres.tif", 2, 41.5, GDT_Float32, "")), 41.5, 1e-4);
  EXPECT_NEAR(z(dem("metre.tif", 2, 41.5, GDT_Float32, "metre")), 41.5, 1e-4);
  EXPECT_NEAR(z(dem("feet.tif", 2, 100, GDT_Float32, "ft")), 30.48, 1e-4);
  EXPECT_NEAR(z(dem("us-feet.tif", 2, 100, GDT_Float32, "US survey foot")), 100 * 1200.0 / 3937.0, 1e-4);
  EXPECT_NEAR(z(dem("scaled.tif", 2, 755, GDT_Int16, "m", 0.1)), 75.5, 1e-9);
  EXPECT_NEAR(z(dem("offset.tif", 2, 55, GDT_Int16, "", 0.5, 100)), 127.5, 1e-9);
  EXPECT_NEAR(z(dem("both-feet.tif", 2, 1000, GDT_Int16, "ft", 0.1, 10)), 110 * 0.3048, 1e-9);
  try {
    (void)z(dem("furlong.tif", 2, 1, GDT_Float32, "furlong"));
    FAIL() << "an unknown unit was read as metres";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("furlong.tif: its elevations are in 'furlong'"), std::string::npos)
        << e.what();
  }
}

TEST_F(Geodata, ADemCoversTheAreaByItsPixelsFootprints) {
  // 24 m pixels from 10 m south-west of the corner: 4 x 3 of them reach
  // 86 m east and 62 m north, over the 77 x 50 m box. The grid uavplan
  // resamples to (24 m cells) reaches 96 m east and 72 m north, past the
  // box and the DEM: no matter, the box is covered.
  EXPECT_NO_THROW((void)geodata::read_dem(dem("coarse.tif", 24, 8, GDT_Float32, "", NAN, NAN, 96, 72), frame_,
                                          box(77, 50), 100000));
  // Pixels that stop 5 m short of the box's east edge: refused, saying so.
  try {
    (void)geodata::read_dem(dem("short.tif", 24, 8, GDT_Float32, "", NAN, NAN, 72, 90), frame_, box(77, 50), 100000);
    FAIL() << "a DEM short of the area was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the DEM's pixels do not cover the area's box"), std::string::npos)
        << e.what();
  }
}

using test::error_of;

TEST_F(Geodata, ACsvRowIsNamedByItsLineAsASpreadsheetCountsItAndItsId) {
  // Header = line 1; an empty line (GDAL skips it: no feature) and a quoted
  // cell over two lines before the bad row: GDAL's feature 3 is on line 6.
  geodata::ObstacleSource source;
  source.file = write("rows.csv",
                      "id,lat,lon,radius_m,height_m\r\n"
                      "a,12.2332,109.1146,1,4\r\n"
                      "\r\n"
                      "\"b\nnote\",12.2333,109.1147,1,4\r\n"
                      "c,12.2334,109.1148,1,four\r\n");
  auto e = error_of([&] { (void)geodata::read_obstacles(source, frame_, 1000); });
  EXPECT_NE(e.find("rows.csv: line 6 ('c'): height_m 'four' is not a number"), std::string::npos) << e;
  // No id: the line alone.
  source.file = write("anonymous.csv", "lat,lon,radius_m,height_m\n12.2332,109.1146,1,4\n12.2333,109.1147,x,4\n");
  e = error_of([&] { (void)geodata::read_obstacles(source, frame_, 1000); });
  EXPECT_NE(e.find("anonymous.csv: line 3: radius_m 'x' is not a number"), std::string::npos) << e;
}

TEST_F(Geodata, AVrtDemIsRefusedSayingWhyAndWhatIsRead) {
  const std::string tif = dem("under.tif", 2, 41.5, GDT_Float32, "");
  const std::string vrt = write("dem.vrt",
                                "<VRTDataset rasterXSize=\"60\" rasterYSize=\"45\">\n"
                                "  <VRTRasterBand dataType=\"Float32\" band=\"1\">\n"
                                "    <SimpleSource><SourceFilename>" +
                                    tif +
                                    "</SourceFilename></SimpleSource>\n"
                                    "  </VRTRasterBand>\n</VRTDataset>\n");
  const auto e = error_of([&] { (void)geodata::read_dem(vrt, frame_, box(77, 50), 100000); });
  EXPECT_NE(e.find("a GDAL virtual raster (VRT), refused on purpose: a VRT can open other files"), std::string::npos)
      << e;
  EXPECT_NE(e.find("GeoTIFF"), std::string::npos) << e;
  EXPECT_NE(e.find("gdal_translate"), std::string::npos) << e;
}

}  // namespace
}  // namespace uavplan
