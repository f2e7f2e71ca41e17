#include "uavplan/world/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"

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

// A header is 5 to 7 lines (ncols, nrows, xll, yll, cellsize or dx and dy,
// NODATA_value) of a few dozen characters: these bounds only stop a hostile
// file from being read whole as one "line".
constexpr std::size_t kMaxHeaderLines = 16;
constexpr std::size_t kMaxHeaderLineChars = 256;

// Skips blanks and empty lines, counting the lines; true where a header line
// starts (a letter), false at the data (a number) or the end.
bool at_header_line(std::istream& in, int& line) {
  for (;;) {
    const int c = in.peek();
    if (c == '\n') ++line;
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') return c != EOF && std::isalpha(c);
    in.get();
  }
}

// The rest of this line, newline consumed; at most kMaxHeaderLineChars.
std::string header_line(std::istream& in, const std::string& where) {
  std::string text;
  for (int c = in.get(); c != EOF && c != '\n'; c = in.get()) {
    if (text.size() == kMaxHeaderLineChars)
      throw std::runtime_error(where + ": expected a header line of at most " + std::to_string(kMaxHeaderLineChars) +
                               " characters");
    text.push_back(static_cast<char>(c));
  }
  return text;
}

}  // namespace

std::map<std::string, std::string> read_esri_ascii_header(std::istream& in, const std::string& shown) {
  std::map<std::string, std::string> header;
  std::map<std::string, int> first_line;
  // A byte-order mark (a Windows editor's) before the first key is no part of it.
  if (in.peek() == 0xef) {
    char bom[3] = {};
    in.read(bom, 3);
    if (!(in.gcount() == 3 && bom[1] == '\xbb' && bom[2] == '\xbf')) {
      in.clear();
      in.seekg(0);
    }
  }
  for (int line = 1; at_header_line(in, line); ++line) {
    const std::string where = shown + ":" + std::to_string(line);
    if (header.size() == kMaxHeaderLines)
      throw std::runtime_error(where + ": expected the values after at most " + std::to_string(kMaxHeaderLines) +
                               " header lines");
    std::istringstream words(header_line(in, where));
    std::string key, value, extra;
    words >> key >> value;
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return std::tolower(c); });
    if (value.empty() || words >> extra)
      throw std::runtime_error(where + ": header line " + io::printable(key) + ": expected one key and one value");
    // GDAL keeps a repeated key's first value: a header that says two
    // things is refused rather than read as one of them.
    if (const auto [first, fresh] = first_line.emplace(key, line); !fresh)
      throw std::runtime_error(where + ": header key " + io::printable(key) + " is given twice (first on line " +
                               std::to_string(first->second) + ")");
    header.emplace(key, value);
  }
  return header;
}

ElevationGrid read_esri_ascii_grid(const std::string& path, double ref_alt_m) {
  std::error_code ec;
  // A FIFO or device would block or never end.
  if (!std::filesystem::is_regular_file(path, ec)) grid_error(path, "no such regular file");
  std::ifstream in(path);
  if (!in) grid_error(path, "cannot be opened");

  std::map<std::string, std::string> header = read_esri_ascii_header(in, "terrain grid " + path);
  for (const char* required : {"ncols", "nrows", "cellsize"})
    if (!header.count(required)) grid_error(path, std::string("header has no ") + required);
  const bool corner = header.count("xllcorner") && header.count("yllcorner");
  const bool center = header.count("xllcenter") && header.count("yllcenter");
  if (!corner && !center) grid_error(path, "header needs xllcorner/yllcorner or xllcenter/yllcenter");

  ElevationGrid g;
  const double cols = parse_number(path, header["ncols"], "ncols");
  const double rows = parse_number(path, header["nrows"], "nrows");
  if (cols < 1 || rows < 1 || cols != std::floor(cols) || rows != std::floor(rows))
    grid_error(path, "ncols and nrows: expected positive integers");
  // What a DDS world carries (MAX_TERRAIN_CELLS), as a DEM is resampled to.
  if (cols * rows > static_cast<double>(mission::limits::kMaxTerrainCells))
    grid_error(path, "ncols x nrows: expected at most " + std::to_string(mission::limits::kMaxTerrainCells) + " cells");
  g.cols = static_cast<int>(cols);
  g.rows = static_cast<int>(rows);
  g.cell_size = parse_number(path, header["cellsize"], "cellsize");
  if (g.cell_size <= 0 || g.cell_size > mission::limits::kMaxCoordinateM)
    grid_error(path, "cellsize: expected a positive number up to 100 km");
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
      if (v < mission::limits::kMinElevationM || v > mission::limits::kMaxElevationM)
        grid_error(path, "value at row " + std::to_string(file_row + 1) + ", column " + std::to_string(col + 1) +
                             ": expected an elevation in -1000..10000 m AMSL");
      g.z[static_cast<std::size_t>(row * g.cols + col)] = v - ref_alt_m;
    }
  }
  if (in >> token) grid_error(path, "more values than ncols x nrows");
  return g;
}

}  // namespace uavplan::world
