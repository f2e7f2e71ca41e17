// Geodesy on known points, and terrain interpolation and grid files.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "uavplan/geodesy/local_frame.hpp"
#include "uavplan/world/terrain.hpp"

using namespace uavplan;

TEST(Geodesy, OriginIsZeroAndHeightIsAnOffsetFromTheReference) {
  const geodesy::LocalFrame f(12.233106, 109.114506, 5.0);
  const Vec2 o = f.to_enu(12.233106, 109.114506);
  EXPECT_NEAR(o.x(), 0, 1e-9);
  EXPECT_NEAR(o.y(), 0, 1e-9);
  EXPECT_DOUBLE_EQ(f.to_geodetic({0, 0, 2}).alt_amsl_m, 7.0);
}

TEST(Geodesy, ArcLengthsOfAMilliDegreeAtTheEquatorMatchWgs84) {
  // WGS84: 1 degree of latitude at the equator is 110574.3 m, of longitude
  // 111319.5 m.
  const geodesy::LocalFrame f(0, 0, 0);
  EXPECT_NEAR(f.to_enu(0.001, 0).y(), 110.5743, 1e-3);
  EXPECT_NEAR(f.to_enu(0, 0.001).x(), 111.3195, 1e-3);
  EXPECT_NEAR(f.to_enu(0.001, 0).x(), 0, 1e-6);
}

TEST(Geodesy, RoundTripsWithinAMicroDegree) {
  const geodesy::LocalFrame f(12.233106, 109.114506, 0);
  const Vec2 e = f.to_enu(12.233411, 109.115187);
  const auto g = f.to_geodetic({e.x(), e.y(), 2});
  EXPECT_NEAR(g.lat_deg, 12.233411, 1e-9);
  EXPECT_NEAR(g.lon_deg, 109.115187, 1e-9);
}

namespace {

world::ElevationGrid two_by_two() {
  world::ElevationGrid g;
  g.cols = 2;
  g.rows = 2;
  g.x0 = 0;
  g.y0 = 0;
  g.cell_size = 10;
  g.z = {0, 10, 20, 30};  // south row 0, 10; north row 20, 30
  return g;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(Terrain, BilinearInsideAndNearestEdgeOutside) {
  const auto t = world::Terrain::grid(two_by_two());
  EXPECT_DOUBLE_EQ(t.height_at(0, 0), 0);
  EXPECT_DOUBLE_EQ(t.height_at(10, 10), 30);
  EXPECT_DOUBLE_EQ(t.height_at(5, 5), 15);
  EXPECT_DOUBLE_EQ(t.height_at(2.5, 0), 2.5);
  EXPECT_DOUBLE_EQ(t.height_at(-50, -50), 0);  // south-west edge value
  EXPECT_DOUBLE_EQ(t.height_at(100, 5), 20);   // east edge, half-way up
  EXPECT_DOUBLE_EQ(world::Terrain::flat(3).height_at(1e6, -1e6), 3);
}

TEST(Terrain, ReadsAnEsriGridNorthRowFirst) {
  const auto path = write_temp("g.asc", "ncols 2\nnrows 2\nxllcorner -5\nyllcorner -5\ncellsize 10\n20 30\n0 10\n");
  const auto g = world::read_esri_ascii_grid(path, 0);
  EXPECT_EQ(g.cols, 2);
  EXPECT_DOUBLE_EQ(g.x0, 0);  // corner + half a cell
  const auto t = world::Terrain::grid(g);
  EXPECT_DOUBLE_EQ(t.height_at(5, 5), 15);
  EXPECT_DOUBLE_EQ(t.height_at(10, 0), 10);
}

TEST(Terrain, BadGridFilesAreClearErrors) {
  EXPECT_THROW(world::read_esri_ascii_grid("/nonexistent.asc", 0), std::runtime_error);
  const auto short_file = write_temp("s.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n");
  EXPECT_THROW(world::read_esri_ascii_grid(short_file, 0), std::runtime_error);
  const auto bad_value = write_temp("b.asc", "ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\nabc\n");
  EXPECT_THROW(world::read_esri_ascii_grid(bad_value, 0), std::runtime_error);
  const auto nodata =
      write_temp("n.asc", "ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n-9999\n");
  EXPECT_THROW(world::read_esri_ascii_grid(nodata, 0), std::runtime_error);
  const auto no_cellsize = write_temp("c.asc", "ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\n5\n");
  EXPECT_THROW(world::read_esri_ascii_grid(no_cellsize, 0), std::runtime_error);
}

namespace {

std::string header_error(const std::string& text) {
  std::istringstream in(text);
  try {
    world::read_esri_ascii_header(in, "g.asc");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Terrain, GridHeaderLeavesTheStreamAtTheData) {
  std::istringstream in("NCOLS 2\r\n\n  nrows   1\ncellsize 10\n  7 8\n");
  const auto header = world::read_esri_ascii_header(in, "g.asc");
  EXPECT_EQ(header.at("ncols"), "2");
  EXPECT_EQ(header.at("nrows"), "1");
  EXPECT_EQ(header.size(), 3u);
  double a = 0, b = 0;
  in >> a >> b;
  EXPECT_EQ(a, 7);
  EXPECT_EQ(b, 8);
}

TEST(Terrain, GridHeaderKeyGivenTwiceNamesTheLineInAnyCase) {
  // Line numbers count blank lines: they are the lines an editor shows.
  EXPECT_EQ(header_error("ncols 2\n\ncellsize 1\nCellSize 1\n5\n"),
            "g.asc:4: header key cellsize is given twice (first on line 3)");
  EXPECT_EQ(header_error("ncols 2\nnrows\n5\n"), "g.asc:2: header line nrows: expected one key and one value");
  EXPECT_EQ(header_error("ncols 2 nrows 2\n5\n"), "g.asc:1: header line ncols: expected one key and one value");
  EXPECT_NE(header_error("ncols " + std::string(300, '9') + "\n").find("g.asc:1: expected a header line of at most"),
            std::string::npos);
  std::string many;
  for (int k = 0; k < 17; ++k) many += "key" + std::string(1, static_cast<char>('a' + k)) + " 1\n";
  EXPECT_EQ(header_error(many), "g.asc:17: expected the values after at most 16 header lines");
}
