#include "uavplan/world/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace uavplan::world {

Terrain Terrain::flat(double height) {
  Terrain t;
  t.flat_ = height;
  return t;
}

Terrain Terrain::grid(ElevationGrid grid) {
  Terrain t;
  t.grid_ = std::move(grid);
  return t;
}

double Terrain::bilinear(double x, double y) const {
  const ElevationGrid& g = grid_;
  // Continuous cell coordinates, clamped so that outside the grid the
  // nearest edge value holds.
  const double u = std::clamp((x - g.x0) / g.cell_size, 0.0, static_cast<double>(g.cols - 1));
  const double v = std::clamp((y - g.y0) / g.cell_size, 0.0, static_cast<double>(g.rows - 1));
  const int c0 = std::min(static_cast<int>(u), std::max(g.cols - 2, 0));
  const int r0 = std::min(static_cast<int>(v), std::max(g.rows - 2, 0));
  const int c1 = std::min(c0 + 1, g.cols - 1);
  const int r1 = std::min(r0 + 1, g.rows - 1);
  const double fu = u - c0, fv = v - r0;
  const double south = g.at(r0, c0) * (1 - fu) + g.at(r0, c1) * fu;
  const double north = g.at(r1, c0) * (1 - fu) + g.at(r1, c1) * fu;
  return south * (1 - fv) + north * fv;
}

namespace {

[[noreturn]] void grid_error(const std::string& path, const std::string& what) {
  throw std::runtime_error("terrain grid " + path + ": " + what);
}

double parse_number(const std::string& path, const std::string& token, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(token, &used);
    if (used != token.size() || !std::isfinite(v)) throw std::invalid_argument(token);
    return v;
  } catch (const std::exception&) {
    grid_error(path, what + ": expected a finite number, got '" + token + "'");
  }
}

}  // namespace

ElevationGrid read_esri_ascii_grid(const std::string& path, double ref_alt_m) {
  std::error_code ec;
  // A FIFO or device would block or never end.
  if (!std::filesystem::is_regular_file(path, ec)) grid_error(path, "no such regular file");
  std::ifstream in(path);
  if (!in) grid_error(path, "cannot be opened");

  std::map<std::string, std::string> header;
  std::string key;
  // The header is 5 or 6 "key value" lines; data starts at the first number.
  while (in >> std::ws && in.peek() != EOF && std::isalpha(in.peek())) {
    std::string value;
    in >> key >> value;
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return std::tolower(c); });
    if (!header.emplace(key, value).second) grid_error(path, "header key " + key + " is given twice");
    if (header.size() > 16) grid_error(path, "expected a header of at most 6 lines");
  }
  for (const char* required : {"ncols", "nrows", "cellsize"})
    if (!header.count(required)) grid_error(path, std::string("header has no ") + required);
  const bool corner = header.count("xllcorner") && header.count("yllcorner");
  const bool center = header.count("xllcenter") && header.count("yllcenter");
  if (!corner && !center) grid_error(path, "header needs xllcorner/yllcorner or xllcenter/yllcenter");

  ElevationGrid g;
  const double cols = parse_number(path, header["ncols"], "ncols");
  const double rows = parse_number(path, header["nrows"], "nrows");
  if (cols < 1 || rows < 1 || cols != std::floor(cols) || rows != std::floor(rows) || cols * rows > 5e7)
    grid_error(path, "ncols and nrows: expected positive integers");
  g.cols = static_cast<int>(cols);
  g.rows = static_cast<int>(rows);
  g.cell_size = parse_number(path, header["cellsize"], "cellsize");
  if (g.cell_size <= 0 || g.cell_size > 1e5) grid_error(path, "cellsize: expected a positive number up to 100 km");
  const double half = corner ? 0.5 * g.cell_size : 0.0;
  g.x0 = parse_number(path, header[corner ? "xllcorner" : "xllcenter"], "xll") + half;
  g.y0 = parse_number(path, header[corner ? "yllcorner" : "yllcenter"], "yll") + half;
  const bool has_nodata = header.count("nodata_value") > 0;
  const double nodata = has_nodata ? parse_number(path, header["nodata_value"], "NODATA_value") : 0.0;

  g.z.assign(static_cast<std::size_t>(g.cols) * static_cast<std::size_t>(g.rows), 0.0);
  std::string token;
  for (int file_row = 0; file_row < g.rows; ++file_row) {
    const int row = g.rows - 1 - file_row;  // the file lists the north row first
    for (int col = 0; col < g.cols; ++col) {
      if (!(in >> token)) grid_error(path, "expected " + std::to_string(g.rows * g.cols) + " values, got fewer");
      const double v = parse_number(path, token, "value at row " + std::to_string(file_row + 1));
      if (has_nodata && v == nodata)
        grid_error(path, "NODATA at row " + std::to_string(file_row + 1) + ", column " + std::to_string(col + 1) +
                             ": every cell needs an elevation");
      if (v < -1000 || v > 10000)
        grid_error(path, "value at row " + std::to_string(file_row + 1) + ", column " + std::to_string(col + 1) +
                             ": expected an elevation in -1000..10000 m AMSL");
      g.z[static_cast<std::size_t>(row * g.cols + col)] = v - ref_alt_m;
    }
  }
  if (in >> token) grid_error(path, "more values than ncols x nrows");
  return g;
}

}  // namespace uavplan::world
