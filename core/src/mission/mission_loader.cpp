#include "uavplan/mission/mission_loader.hpp"

#include "uavplan/io/number_text.hpp"
#include "uavplan/io/printable.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "uavplan/cost/momentum_power.hpp"
#include "uavplan/geodata/geodata.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"

namespace uavplan::mission {

namespace {

// Reads one YAML document with the key path of every node, so that each
// error can say where it is and what was expected.
class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& what) const {
    std::ostringstream msg;
    msg << origin_;
    if (node && node.Mark().line >= 0) msg << ":" << node.Mark().line + 1;
    msg << ": " << (path.empty() ? "(top level)" : path) << ": " << what;
    throw MissionError(msg.str());
  }

  // A map whose keys must all be in `allowed`.
  void expect_map(const YAML::Node& node, const std::string& path, const std::vector<const char*>& allowed) const {
    if (!node.IsMap()) fail(node, path, "expected a mapping");
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) fail(kv.first, path, "expected plain keys");
      const auto key = kv.first.Scalar();
      // yaml-cpp keeps both and answers the first: a silent override.
      if (!seen.insert(key).second) fail(kv.first, join(path, key), "is given twice");
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(kv.first, join(path, key), "unknown key, expected one of: " + list);
      }
    }
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a number");
    double v = 0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, path, "expected a number, got '" + shown(node.Scalar()) + "'");
    }
    if (!std::isfinite(v)) fail(node, path, "expected a finite number, got '" + shown(node.Scalar()) + "'");
    return v;
  }

  // A number in [lo, hi] (the physical range of limits.hpp).
  double in_range(const YAML::Node& node, const std::string& path, double lo, double hi, const char* unit) const {
    const double v = number(node, path);
    if (v < lo || v > hi) {
      fail(node, path,
           "expected " + io::number_text(lo) + " to " + io::number_text(hi) + (unit[0] ? " " : "") + unit + ", got " +
               shown(node.Scalar()));
    }
    return v;
  }

  // A scalar as it may be echoed in a message: cut, and printable only.
  static std::string shown(const std::string& text) {
    const std::string out = io::printable(text.substr(0, 40));
    return text.size() > 40 ? out + "..." : out;
  }

  double non_negative(const YAML::Node& node, const std::string& path) const {
    const double v = number(node, path);
    if (v < 0) fail(node, path, "expected a non-negative number, got " + shown(node.Scalar()));
    return v;
  }

  double positive(const YAML::Node& node, const std::string& path) const {
    const double v = number(node, path);
    if (v <= 0) fail(node, path, "expected a positive number, got " + shown(node.Scalar()));
    return v;
  }

  long long integer(const YAML::Node& node, const std::string& path, long long lo, long long hi) const {
    const double v = number(node, path);
    if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail(
          node, path,
          "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + shown(node.Scalar()));
    return static_cast<long long>(v);
  }

  std::string text(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a string");
    // Ids, names and file names reach the terminal: no control characters.
    if (!io::is_printable(node.Scalar()))
      fail(node, path,
           "contains a control character (or a bidi or invisible one) or bytes that are not UTF-8: '" +
               shown(node.Scalar()) + "'");
    return node.Scalar();
  }

  bool boolean(const YAML::Node& node, const std::string& path) const {
    if (node.IsScalar() && (node.Scalar() == "true" || node.Scalar() == "false")) return node.Scalar() == "true";
    fail(node, path, "expected true or false");
  }

  // [a, b] of finite numbers.
  std::vector<double> numbers(const YAML::Node& node, const std::string& path, std::size_t count) const {
    if (!node.IsSequence() || node.size() != count)
      fail(node, path, "expected a list of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) out.push_back(number(node[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  // Calls `read(value, path)` when `key` is present in `map`.
  template <class Fn>
  void optional(const YAML::Node& map, const std::string& path, const char* key, Fn read) const {
    if (const YAML::Node child = map[key]; child) read(child, join(path, key));
  }

  YAML::Node required(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node child = map[key];
    if (!child) fail(map, join(path, key), "is required");
    return child;
  }

  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

struct Context {
  const Reader& r;
  std::filesystem::path base_dir;
  Frame frame = Frame::enu;
  std::optional<geodesy::LocalFrame> geo;
  double ref_alt = 0;
};

// Horizontal ENU position of a {lat, lon} or {x, y} mapping.
Vec2 read_position(const Context& c, const YAML::Node& node, const std::string& path) {
  if (c.frame == Frame::geodetic) {
    const double lat = c.r.number(c.r.required(node, path, "lat"), path + ".lat");
    const double lon = c.r.number(c.r.required(node, path, "lon"), path + ".lon");
    if (std::abs(lat) > 90 || std::abs(lon) > 180)
      c.r.fail(node, path, "expected lat in [-90, 90], lon in [-180, 180]");
    if (const double d = c.geo->distance_m(lat, lon); !(d <= limits::kMaxGeodeticDistanceM))
      c.r.fail(
          node, path,
          "is " + io::number_text(std::round(d / 100) / 10) + " km from the area's south-west corner (at most 141 km)");
    return c.geo->to_enu(lat, lon);
  }
  return {c.r.number(c.r.required(node, path, "x"), path + ".x"),
          c.r.number(c.r.required(node, path, "y"), path + ".y")};
}

// Sets the decision box to the polygon's bounding box and checks the
// polygon is a simple one of bounded size.
void set_polygon(const Reader& r, const YAML::Node& node, const std::string& path, geometry::Polygon polygon,
                 world::Area& area) {
  if (const auto problem = geometry::simple_polygon_problem(polygon)) r.fail(node, path, *problem);
  const auto [lo, hi] = geometry::bounding_box(polygon);
  area.x_min_m = lo.x();
  area.y_min_m = lo.y();
  area.width_m = hi.x();
  area.depth_m = hi.y();
  area.polygon = std::move(polygon);
}

void check_extent(const Reader& r, const YAML::Node& node, const std::string& path, const world::Area& area) {
  const double w = area.width_m - area.x_min_m, d = area.depth_m - area.y_min_m;
  if (w <= 0.01 || d <= 0.01) r.fail(node, path, "the corners do not span an area (width and depth must be positive)");
  if (w > limits::kMaxAreaExtentM || d > limits::kMaxAreaExtentM)
    r.fail(node, path,
           "the area is " + io::number_text(w) + " x " + io::number_text(d) + " m; expected at most 50 km a side");
}

geometry::Polygon read_enu_polygon(const Reader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() < 3 || node.size() > limits::kMaxPolygonVertices)
    r.fail(node, path, "expected 3 to 1024 vertices, each [x, y]");
  geometry::Polygon polygon;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    const auto v = r.numbers(node[i], p, 2);
    if (std::abs(v[0]) > limits::kMaxCoordinateM || std::abs(v[1]) > limits::kMaxCoordinateM)
      r.fail(node[i], p, "expected coordinates within 100 km of the origin");
    polygon.emplace_back(v[0], v[1]);
  }
  return polygon;
}

void read_area(Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const YAML::Node area = r.required(root, "", "area");
  if (c.frame == Frame::geodetic)
    r.expect_map(area, "area", {"corners", "ref_alt_m", "height_m"});
  else
    r.expect_map(area, "area", {"size_m", "polygon_m", "origin", "ref_alt_m", "height_m"});
  r.optional(area, "area", "ref_alt_m", [&](const YAML::Node& n, const std::string& p) {
    c.ref_alt = r.in_range(n, p, limits::kMinElevationM, limits::kMaxElevationM, "m AMSL");
  });
  m.world.area.height_m = r.positive(r.required(area, "area", "height_m"), "area.height_m");
  if (m.world.area.height_m > limits::kMaxHeightM)
    r.fail(area["height_m"], "area.height_m",
           "expected at most 10000 m, got " + Reader::shown(area["height_m"].Scalar()));

  if (c.frame == Frame::enu) {
    if (area["size_m"] && area["polygon_m"]) r.fail(area, "area", "expected one of size_m or polygon_m, not both");
    if (area["polygon_m"]) {
      set_polygon(r, area["polygon_m"], "area.polygon_m", read_enu_polygon(r, area["polygon_m"], "area.polygon_m"),
                  m.world.area);
      check_extent(r, area["polygon_m"], "area.polygon_m", m.world.area);
    } else {
      const YAML::Node size = r.required(area, "area", "size_m");
      const auto wd = r.numbers(size, "area.size_m", 2);
      if (wd[0] <= 0 || wd[1] <= 0) r.fail(size, "area.size_m", "expected a positive width and depth");
      m.world.area.width_m = wd[0];
      m.world.area.depth_m = wd[1];
      check_extent(r, size, "area.size_m", m.world.area);
    }
    r.optional(area, "area", "origin", [&](const YAML::Node& n, const std::string& p) {
      r.expect_map(n, p, {"lat", "lon"});
      const double lat = r.in_range(r.required(n, p, "lat"), p + ".lat", -90, 90, "degrees");
      const double lon = r.in_range(r.required(n, p, "lon"), p + ".lon", -180, 180, "degrees");
      c.geo.emplace(lat, lon, c.ref_alt);  // for vehicle files; positions stay in x/y
    });
    return;
  }
  const YAML::Node corners = r.required(area, "area", "corners");
  if (!corners.IsSequence() || corners.size() < 2 || corners.size() > limits::kMaxPolygonVertices)
    r.fail(corners, "area.corners", "expected 2 opposite corners, or 3 or more in order (a polygon), each [lat, lon]");
  std::vector<std::pair<double, double>> latlon;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const std::string p = "area.corners[" + std::to_string(i) + "]";
    const auto v = r.numbers(corners[i], p, 2);
    if (std::abs(v[0]) > 90 || std::abs(v[1]) > 180) r.fail(corners[i], p, "expected [lat, lon] in degrees");
    latlon.emplace_back(v[0], v[1]);
  }
  double lat0 = 90, lon0 = 180;
  // The western-most longitude, also for a field across the 180th meridian
  // (corners at 179.99 and -179.99: the west is the positive one).
  double lon_min = INFINITY, lon_max = -INFINITY;
  for (const auto& [lat, lon] : latlon) {
    lat0 = std::min(lat0, lat);
    lon_min = std::min(lon_min, lon);
    lon_max = std::max(lon_max, lon);
  }
  if (lon_max - lon_min > 180)
    for (const auto& [lat, lon] : latlon) lon0 = std::min(lon0, lon < 0 ? lon + 360 : lon);
  else
    lon0 = lon_min;
  if (lon0 >= 180) lon0 -= 360;
  c.geo.emplace(lat0, lon0, c.ref_alt);
  for (std::size_t i = 0; i < latlon.size(); ++i)
    if (!(c.geo->distance_m(latlon[i].first, latlon[i].second) <= limits::kMaxGeodeticDistanceM))
      r.fail(corners[i], "area.corners[" + std::to_string(i) + "]",
             "is more than 141 km from the south-west corner: the field is too large or wraps the Earth");
  if (latlon.size() == 2) {
    double width = 0, depth = 0;
    for (const auto& [lat, lon] : latlon) {
      const Vec2 e = c.geo->to_enu(lat, lon);
      width = std::max(width, e.x());
      depth = std::max(depth, e.y());
    }
    m.world.area.width_m = width;
    m.world.area.depth_m = depth;
  } else {
    geometry::Polygon polygon;
    for (const auto& [lat, lon] : latlon) polygon.push_back(c.geo->to_enu(lat, lon));
    set_polygon(r, corners, "area.corners", std::move(polygon), m.world.area);
  }
  check_extent(r, corners, "area.corners", m.world.area);
}

void read_terrain(Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  m.world.terrain = world::Terrain::flat(0);  // default: flat at ref_alt_m
  const YAML::Node terrain = root["terrain"];
  if (!terrain) return;
  r.expect_map(terrain, "terrain", {"flat_m", "grid", "dem"});
  if (static_cast<int>(bool(terrain["flat_m"])) + bool(terrain["grid"]) + bool(terrain["dem"]) > 1)
    r.fail(terrain, "terrain", "expected one of flat_m, grid or dem");
  if (terrain["dem"]) {
    if (!c.geo) r.fail(terrain["dem"], "terrain.dem", "a DEM needs a geodetic mission (or area.origin)");
    std::filesystem::path file = r.text(terrain["dem"], "terrain.dem");
    if (file.is_relative()) file = c.base_dir / file;
    m.input_files.push_back(file.string());
    try {
      m.world.terrain =
          world::Terrain::grid(geodata::read_dem(file.string(), *c.geo, m.world.area, limits::kMaxTerrainCells));
    } catch (const std::exception& e) {
      r.fail(terrain["dem"], "terrain.dem", e.what());
    }
    return;
  }
  if (terrain["flat_m"]) {
    m.world.terrain = world::Terrain::flat(
        r.in_range(terrain["flat_m"], "terrain.flat_m", limits::kMinElevationM, limits::kMaxElevationM, "m AMSL") -
        c.ref_alt);
    return;
  }
  if (!terrain["grid"]) r.fail(terrain, "terrain", "expected flat_m, grid or dem");
  std::filesystem::path file = r.text(terrain["grid"], "terrain.grid");
  if (file.is_relative()) file = c.base_dir / file;
  world::ElevationGrid grid;
  m.input_files.push_back(file.string());
  try {
    grid = world::read_esri_ascii_grid(file.string(), c.ref_alt);
  } catch (const std::exception& e) {
    r.fail(terrain["grid"], "terrain.grid", e.what());
  }
  const double half = 0.5 * grid.cell_size;
  const double x_lo = grid.x0 - half, y_lo = grid.y0 - half;
  const double x_hi = grid.x0 + (grid.cols - 1) * grid.cell_size + half;
  const double y_hi = grid.y0 + (grid.rows - 1) * grid.cell_size + half;
  const auto& a = m.world.area;
  const double eps = 1e-6;
  if (x_lo > a.x_min_m + eps || y_lo > a.y_min_m + eps || x_hi < a.width_m - eps || y_hi < a.depth_m - eps) {
    using io::number_text;
    std::ostringstream msg;
    msg << "the grid covers x [" << number_text(x_lo) << ", " << number_text(x_hi) << "], y [" << number_text(y_lo)
        << ", " << number_text(y_hi) << "] but must cover the area x [" << number_text(a.x_min_m) << ", "
        << number_text(a.width_m) << "], y [" << number_text(a.y_min_m) << ", " << number_text(a.depth_m) << "]";
    r.fail(terrain["grid"], "terrain.grid", msg.str());
  }
  m.world.terrain = world::Terrain::grid(std::move(grid));
}

Vec3 read_endpoint(const Context& c, const YAML::Node& root, const char* key, const Mission& m) {
  const Reader& r = c.r;
  const YAML::Node node = r.required(root, "", key);
  if (c.frame == Frame::geodetic)
    r.expect_map(node, key, {"lat", "lon", "agl_m"});
  else
    r.expect_map(node, key, {"x", "y", "agl_m"});
  const Vec2 xy = read_position(c, node, key);
  const double agl = r.in_range(r.required(node, key, "agl_m"), std::string(key) + ".agl_m", -limits::kMaxHeightM,
                                limits::kMaxHeightM, "m");
  // On the ground counts too: Eq. 14 makes h <= 0 infinite, so no path from
  // there could ever be feasible.
  if (agl <= 0) r.fail(node["agl_m"], std::string(key) + ".agl_m", "is on or below the terrain (expected agl_m > 0)");
  return {xy.x(), xy.y(), m.world.terrain.height_at(xy.x(), xy.y()) + agl};
}

// obstacles_from: one {file, radius_m, height_m, severity} or a list of them.
void read_obstacle_files(const Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const YAML::Node from = root["obstacles_from"];
  if (!from) return;
  if (!c.geo) r.fail(from, "obstacles_from", "needs a geodetic mission (or area.origin)");
  std::vector<std::pair<YAML::Node, std::string>> sources;
  if (from.IsSequence())
    for (std::size_t i = 0; i < from.size(); ++i)
      sources.emplace_back(from[i], "obstacles_from[" + std::to_string(i) + "]");
  else
    sources.emplace_back(from, "obstacles_from");
  std::set<std::string> ids;
  for (const auto& o : m.world.obstacles) ids.insert(o.id);
  for (const auto& o : m.world.prisms) ids.insert(o.id);
  for (const auto& [node, path] : sources) {
    r.expect_map(node, path, {"file", "radius_m", "height_m", "severity", "allow_empty"});
    geodata::ObstacleSource source;
    std::filesystem::path file = r.text(r.required(node, path, "file"), path + ".file");
    if (file.is_relative()) file = c.base_dir / file;
    source.file = file.string();
    m.input_files.push_back(source.file);
    r.optional(node, path, "radius_m", [&](const auto& n, const auto& p) {
      source.radius_m = r.in_range(n, p, 1e-3, limits::kMaxObstacleRadiusM, "m");
    });
    r.optional(node, path, "height_m", [&](const auto& n, const auto& p) {
      source.height_m = r.in_range(n, p, 1e-3, limits::kMaxHeightM, "m");
    });
    r.optional(node, path, "severity",
               [&](const auto& n, const auto& p) { source.severity = r.in_range(n, p, 0, limits::kMaxSeverity, ""); });
    r.optional(node, path, "allow_empty", [&](const auto& n, const auto& p) { source.allow_empty = r.boolean(n, p); });
    geodata::Obstacles read;
    try {
      read = geodata::read_obstacles(source, *c.geo,
                                     limits::kMaxObstacles - m.world.obstacles.size() - m.world.prisms.size());
    } catch (const std::exception& e) {
      r.fail(node, path, e.what());
    }
    for (auto& cyl : read.cylinders) {
      if (!ids.insert(cyl.id).second) r.fail(node, path, "obstacle id '" + cyl.id.substr(0, 64) + "' is used twice");
      m.world.obstacles.push_back(std::move(cyl));
    }
    for (auto& prism : read.prisms) {
      if (!ids.insert(prism.id).second)
        r.fail(node, path, "obstacle id '" + prism.id.substr(0, 64) + "' is used twice");
      m.world.prisms.push_back(std::move(prism));
    }
  }
  m.world.settle_obstacles_on_terrain();
}

// One prism of the obstacles list: {id, corners: [[lat, lon], ...] (or
// polygon_m: [[x, y], ...]), height_m, severity}. Returns its id.
std::string read_prism(const Context& c, const YAML::Node& node, const std::string& p, std::size_t i, Mission& m) {
  const Reader& r = c.r;
  const char* key = c.frame == Frame::geodetic ? "corners" : "polygon_m";
  r.expect_map(node, p, {"id", key, "height_m", "severity"});
  world::Prism prism;
  prism.id = node["id"] ? r.text(node["id"], p + ".id") : "obstacle-" + std::to_string(i + 1);
  const YAML::Node corners = r.required(node, p, key);
  const std::string at = p + "." + key;
  if (!corners.IsSequence() || corners.size() < 3 || corners.size() > limits::kMaxPolygonVertices)
    r.fail(corners, at, "expected a list of 3 to 1024 corners");
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const auto v = r.numbers(corners[k], at + "[" + std::to_string(k) + "]", 2);
    if (c.frame == Frame::geodetic) {
      if (std::abs(v[0]) > 90 || std::abs(v[1]) > 180) r.fail(corners[k], at, "expected [lat, lon] in degrees");
      if (!(c.geo->distance_m(v[0], v[1]) <= limits::kMaxGeodeticDistanceM))
        r.fail(corners[k], at, "is more than 141 km from the area");
      prism.footprint.push_back(c.geo->to_enu(v[0], v[1]));
    } else {
      prism.footprint.emplace_back(v[0], v[1]);
    }
    if (prism.footprint.back().cwiseAbs().maxCoeff() > limits::kMaxCoordinateM)
      r.fail(corners[k], at, "is more than 100 km from the area");
  }
  if (const auto why = geometry::simple_polygon_problem(prism.footprint)) r.fail(corners, at, *why);
  prism.footprint = world::normalized_footprint(std::move(prism.footprint));
  prism.height = r.positive(r.required(node, p, "height_m"), p + ".height_m");
  if (prism.height > limits::kMaxHeightM) r.fail(node["height_m"], p + ".height_m", "expected at most 10000 m");
  r.optional(node, p, "severity", [&](const YAML::Node& n, const std::string& q) {
    prism.severity = r.in_range(n, q, 0, limits::kMaxSeverity, "");
  });
  m.world.prisms.push_back(std::move(prism));
  return m.world.prisms.back().id;
}

void read_obstacles(const Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const YAML::Node list = root["obstacles"];
  if (!list || list.IsNull()) return;
  if (!list.IsSequence()) r.fail(list, "obstacles", "expected a list of obstacles");
  if (list.size() > limits::kMaxObstacles) r.fail(list, "obstacles", "expected at most 100000 obstacles");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node node = list[i];
    const std::string p = "obstacles[" + std::to_string(i) + "]";
    // A building: a footprint (corners, or polygon_m in an enu mission) and a height.
    if (node.IsMap() && (node["corners"] || node["polygon_m"])) {
      if (!ids.insert(read_prism(c, node, p, i, m)).second)
        r.fail(node, p + ".id", "obstacle id '" + m.world.prisms.back().id + "' is used twice");
      continue;
    }
    if (c.frame == Frame::geodetic)
      r.expect_map(node, p, {"id", "lat", "lon", "radius_m", "height_m", "severity"});
    else
      r.expect_map(node, p, {"id", "x", "y", "radius_m", "height_m", "severity"});
    world::Cylinder cyl;
    cyl.id = node["id"] ? r.text(node["id"], p + ".id") : "obstacle-" + std::to_string(i + 1);
    if (!ids.insert(cyl.id).second) r.fail(node, p + ".id", "obstacle id '" + cyl.id + "' is used twice");
    cyl.center = read_position(c, node, p);
    cyl.radius = r.positive(r.required(node, p, "radius_m"), p + ".radius_m");
    if (cyl.radius > limits::kMaxObstacleRadiusM) r.fail(node["radius_m"], p + ".radius_m", "expected at most 1000 m");
    cyl.height = r.positive(r.required(node, p, "height_m"), p + ".height_m");
    if (cyl.height > limits::kMaxHeightM) r.fail(node["height_m"], p + ".height_m", "expected at most 10000 m");
    if (std::abs(cyl.center.x()) > limits::kMaxCoordinateM || std::abs(cyl.center.y()) > limits::kMaxCoordinateM)
      r.fail(node, p, "is more than 100 km from the area");
    r.optional(node, p, "severity", [&](const YAML::Node& n, const std::string& q) {
      cyl.severity = r.in_range(n, q, 0, limits::kMaxSeverity, "");
    });
    m.world.obstacles.push_back(std::move(cyl));
  }
  m.world.settle_obstacles_on_terrain();
}

// The keys of each energy model's own (mission-file.md): a key of the other
// model than the one named is an error.
constexpr std::initializer_list<const char*> kPaperEnergyKeys = {"p_hover_w", "alpha", "beta", "dt_s"};
constexpr std::initializer_list<const char*> kMomentumEnergyKeys = {
    "mass_kg",        "rotors",        "rotor_radius_m", "drag_area_m2", "profile_power_w", "tip_speed_mps",
    "induced_factor", "hover_power_w", "efficiency",     "avionics_w",   "air_density"};

bool has_key(const YAML::Node& map, std::initializer_list<const char*> keys, std::string& which) {
  for (const char* k : keys)
    if (map[k]) {
      which = k;
      return true;
    }
  return false;
}

EnergyModelKind read_energy_model(const Reader& r, const YAML::Node& e, const std::string& p) {
  EnergyModelKind model = EnergyModelKind::momentum;
  r.optional(e, p, "model", [&](const YAML::Node& n, const std::string& q) {
    const std::string name = r.text(n, q);
    if (name != "momentum" && name != "paper")
      r.fail(n, q, "expected momentum (cost-model.md 4c) or paper (section 4), got '" + Reader::shown(name) + "'");
    model = name == "paper" ? EnergyModelKind::paper : EnergyModelKind::momentum;
  });
  std::string key;
  if (model == EnergyModelKind::momentum && has_key(e, kPaperEnergyKeys, key)) {
    if (e["model"]) r.fail(e[key], p + "." + key, "is a key of the paper energy model, not of model: momentum");
    r.fail(e[key], p + "." + key,
           "is a key of the paper energy model, but the default model is now momentum (cost-model.md 4c): add "
           "`model: paper` to vehicle.energy to keep the paper's model, or remove the paper's keys");
  }
  if (model == EnergyModelKind::paper && has_key(e, kMomentumEnergyKeys, key))
    r.fail(e[key], p + "." + key, "is a key of the momentum energy model, not of model: paper");
  if (e["hover_power_w"] && e["efficiency"])
    r.fail(e, p, "expected one of hover_power_w or efficiency, not both (either sets eta)");
  return model;
}

void read_energy(const Reader& r, const YAML::Node& e, const std::string& p, EnergyParams& en) {
  namespace L = limits;
  std::vector<const char*> allowed{"model", "e_max_j", "reserve"};
  allowed.insert(allowed.end(), kPaperEnergyKeys);
  allowed.insert(allowed.end(), kMomentumEnergyKeys);
  r.expect_map(e, p, allowed);
  en.model = read_energy_model(r, e, p);
  const auto set = [&](const char* key, double& field, double lo, double hi, const char* unit) {
    r.optional(e, p, key, [&](const YAML::Node& n, const std::string& q) { field = r.in_range(n, q, lo, hi, unit); });
  };
  set("e_max_j", en.e_max_j, 1, L::kMaxBatteryJ, "J");
  r.optional(e, p, "reserve", [&](const YAML::Node& n, const std::string& q) {
    en.reserve = r.number(n, q);
    if (en.reserve < 0 || en.reserve >= 1)
      r.fail(n, q, "expected a fraction in [0, 1) of the battery left on landing, got " + Reader::shown(n.Scalar()));
  });
  set("p_hover_w", en.p_hover_w, 0, L::kMaxPowerW, "W");
  set("alpha", en.alpha, 0, L::kMaxPowerCoefficient, "W s^2/m^2");
  set("beta", en.beta, 0, L::kMaxPowerCoefficient, "W s^4/m^2");
  set("dt_s", en.dt_s, L::kMinDtS, L::kMaxDtS, "s");
  auto& mo = en.momentum;
  set("mass_kg", mo.mass_kg, L::kMinPhysicalValue, L::kMaxMassKg, "kg");
  r.optional(e, p, "rotors",
             [&](const auto& n, const auto& q) { mo.rotors = static_cast<int>(r.integer(n, q, 1, L::kMaxRotors)); });
  set("rotor_radius_m", mo.rotor_radius_m, L::kMinPhysicalValue, L::kMaxRotorRadiusM, "m");
  set("drag_area_m2", mo.drag_area_m2, 0, L::kMaxDragAreaM2, "m^2");
  set("profile_power_w", mo.profile_power_w, 0, L::kMaxPowerW, "W");
  set("tip_speed_mps", mo.tip_speed_mps, L::kMinPhysicalValue, L::kMaxTipSpeedMps, "m/s");
  set("induced_factor", mo.induced_factor, 0, L::kMaxInducedFactor, "");
  set("hover_power_w", mo.hover_power_w, 0, L::kMaxPowerW, "W");
  r.optional(e, p, "efficiency", [&](const YAML::Node& n, const std::string& q) {
    const double eta = r.number(n, q);
    if (!(eta > 0 && eta <= 1)) r.fail(n, q, "expected an efficiency in (0, 1], got " + Reader::shown(n.Scalar()));
    mo.efficiency = eta;
  });
  set("avionics_w", mo.avionics_w, 0, L::kMaxPowerW, "W");
  set("air_density", mo.air_density, L::kMinPhysicalValue, L::kMaxAirDensity, "kg/m^3");
  if (en.model == EnergyModelKind::momentum && !mo.efficiency) {
    const double eta = cost::momentum_efficiency(mo);
    if (!(eta > 0 && eta <= 1)) {
      std::ostringstream msg;
      msg << "the rotor efficiency derived from hover_power_w " << mo.hover_power_w << " W is " << eta
          << ", outside (0, 1]: this vehicle needs " << mo.hover_power_w * eta << " W of shaft power to hover "
          << "(cost-model.md 4c); give a higher hover_power_w, or efficiency";
      r.fail(e, p, msg.str());
    }
  }
}

void read_vehicle(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node v = root["vehicle"];
  if (!v) return;
  r.expect_map(
      v, "vehicle",
      {"safety_radius_m", "cruise_speed_mps", "speed_range_mps", "accel_max_mps2", "climb_max_mps", "descent_max_mps",
       "airspeed_max_mps", "warn_clearance_m", "wp_radius_m", "acceptance_radius_m", "energy"});
  auto& veh = m.vehicle;
  namespace L = limits;
  const auto set = [&](const YAML::Node& map, const std::string& path, const char* key, double& field, double lo,
                       double hi, const char* unit) {
    r.optional(map, path, key,
               [&](const YAML::Node& n, const std::string& p) { field = r.in_range(n, p, lo, hi, unit); });
  };
  set(v, "vehicle", "safety_radius_m", veh.safety_radius_m, 0, L::kMaxSafetyRadiusM, "m");
  set(v, "vehicle", "cruise_speed_mps", veh.cruise_speed_mps, L::kMinSpeedMps, L::kMaxSpeedMps, "m/s");
  set(v, "vehicle", "warn_clearance_m", veh.warn_clearance_m, 0, L::kMaxSafetyRadiusM, "m");
  set(v, "vehicle", "wp_radius_m", veh.wp_radius_m, 0, L::kMaxSafetyRadiusM, "m");
  set(v, "vehicle", "acceptance_radius_m", veh.acceptance_radius_m, 0, L::kMaxSafetyRadiusM, "m");
  r.optional(v, "vehicle", "accel_max_mps2", [&](const YAML::Node& n, const std::string& p) {
    veh.accel_max_mps2 = r.number(n, p);
    if (!(veh.accel_max_mps2 >= L::kMinAccelMps2 && veh.accel_max_mps2 < 9.81))
      r.fail(
          n, p,
          "expected an acceleration of 0.001 m/s^2 up to, not including, g (9.81), got " + Reader::shown(n.Scalar()));
  });
  set(v, "vehicle", "climb_max_mps", veh.climb_max_mps, L::kMinRateMps, L::kMaxSpeedMps, "m/s");
  set(v, "vehicle", "descent_max_mps", veh.descent_max_mps, L::kMinRateMps, L::kMaxSpeedMps, "m/s");
  set(v, "vehicle", "airspeed_max_mps", veh.airspeed_max_mps, L::kMinSpeedMps, L::kMaxAirspeedMps, "m/s");
  r.optional(v, "vehicle", "energy",
             [&](const YAML::Node& e, const std::string& p) { read_energy(r, e, p, veh.energy); });
  r.optional(v, "vehicle", "speed_range_mps", [&](const YAML::Node& n, const std::string& p) {
    if (veh.energy.model == EnergyModelKind::paper)
      r.fail(n, p, "the paper energy model flies the cruise speed only: speed_range_mps needs model: momentum");
    const auto range = r.numbers(n, p, 2);
    if (!(range[0] > 0 && range[0] <= range[1] && range[1] <= veh.airspeed_max_mps))
      r.fail(n, p,
             "expected [v_min, v_max] with 0 < v_min <= v_max <= airspeed_max_mps (" +
                 io::number_text(veh.airspeed_max_mps) + " m/s)");
    if (range[0] < L::kMinSpeedMps) r.fail(n, p, "expected v_min of at least 0.1 m/s");
    veh.speed_range = SpeedRange{range[0], range[1]};
  });
}

// wind: {speed_mps, from_deg} (cost-model.md 4d), momentum model only.
void read_wind(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node w = root["wind"];
  if (!w) return;
  if (m.vehicle.energy.model == EnergyModelKind::paper)
    r.fail(w, "wind", "wind acts only through the momentum energy model; remove it, or use model: momentum");
  r.expect_map(w, "wind", {"speed_mps", "from_deg"});
  r.optional(w, "wind", "speed_mps", [&](const YAML::Node& n, const std::string& p) {
    m.wind.speed_mps = r.in_range(n, p, 0, limits::kMaxAirspeedMps, "m/s");
  });
  r.optional(w, "wind", "from_deg", [&](const YAML::Node& n, const std::string& p) {
    m.wind.from_deg = r.in_range(n, p, 0, 360, "degrees (where it blows from, clockwise from north)");
  });
}

void read_weights(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node w = root["weights"];
  if (!w) return;
  r.expect_map(w, "weights", {"range", "safe", "task", "energy"});
  for (auto [key, field] : {std::pair{"range", &m.weights.range}, std::pair{"safe", &m.weights.safe},
                            std::pair{"task", &m.weights.task}, std::pair{"energy", &m.weights.energy}})
    r.optional(w, "weights", key,
               [&](const auto& n, const auto& p) { *field = r.in_range(n, p, 0, limits::kMaxWeight, ""); });
}

void read_planner(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node pl = root["planner"];
  if (!pl) return;
  r.expect_map(pl, "planner",
               {"preset", "algorithm", "waypoints", "particles", "iterations", "seed", "islands", "migration", "params",
                "deadline_s"});
  auto& s = m.planner;
  r.optional(pl, "planner", "preset", [&](const YAML::Node& n, const std::string& p) {
    s.preset = r.text(n, p);
    if (!planning::find_preset(s.preset))
      r.fail(n, p, "expected one of " + planning::preset_names() + ", got '" + Reader::shown(s.preset) + "'");
  });
  r.optional(pl, "planner", "algorithm", [&](const YAML::Node& n, const std::string& p) {
    s.algorithm = r.text(n, p);
    s.algorithm_given = true;
    auto names = optim::algorithm_names();
    names.insert(names.end(), {planning::kRrtStar, planning::kInformedRrtStar, planning::kBitStar});
    if (std::find(names.begin(), names.end(), s.algorithm) == names.end()) {
      std::string list;
      for (const auto& a : names) list += (list.empty() ? "" : ", ") + a;
      r.fail(n, p, "expected one of " + list + ", got '" + s.algorithm + "'");
    }
  });
  r.optional(pl, "planner", "waypoints", [&](const YAML::Node& n, const std::string& p) {
    s.waypoints = n.IsScalar() && n.Scalar() == "auto" ? 0 : static_cast<int>(r.integer(n, p, 1, 64));
  });
  r.optional(pl, "planner", "particles",
             [&](const auto& n, const auto& p) { s.particles = static_cast<int>(r.integer(n, p, 2, 10000)); });
  r.optional(pl, "planner", "iterations",
             [&](const auto& n, const auto& p) { s.iterations = static_cast<int>(r.integer(n, p, 1, 1000000)); });
  r.optional(pl, "planner", "seed",
             [&](const auto& n, const auto& p) { s.seed = static_cast<std::uint64_t>(r.integer(n, p, 0, 1LL << 52)); });
  r.optional(pl, "planner", "islands",
             [&](const auto& n, const auto& p) { s.islands = static_cast<int>(r.integer(n, p, 1, 256)); });
  r.optional(pl, "planner", "deadline_s",
             [&](const auto& n, const auto& p) { s.deadline_s = r.in_range(n, p, 1e-3, limits::kMaxDeadlineS, "s"); });
  r.optional(pl, "planner", "migration", [&](const YAML::Node& mg, const std::string& p) {
    r.expect_map(mg, p, {"interval", "migrants", "timeout_ms"});
    r.optional(mg, p, "interval", [&](const auto& n, const auto& q) {
      s.migration.interval = static_cast<int>(r.integer(n, q, 1, 1000000));
    });
    r.optional(mg, p, "migrants", [&](const auto& n, const auto& q) {
      s.migration.migrants = static_cast<int>(r.integer(n, q, 0, 10000));
    });
    r.optional(mg, p, "timeout_ms", [&](const auto& n, const auto& q) {
      s.migration.timeout_ms = static_cast<int>(r.integer(n, q, 0, 3600000));
    });
  });
  r.optional(pl, "planner", "params", [&](const YAML::Node& params, const std::string& p) {
    if (params.IsNull()) return;
    if (!params.IsMap()) r.fail(params, p, "expected a mapping of option names to numbers");
    for (const auto& kv : params) {
      const auto key = kv.first.Scalar();
      s.params[key] = r.number(kv.second, p + "." + key);
    }
  });
  if (s.migration.migrants >= s.particles)
    r.fail(pl, "planner.migration.migrants", "expected fewer migrants than particles");
  if (const auto why = planner_budget_problem(s)) r.fail(pl, "planner", *why);
}

Mission read_mission(const YAML::Node& root, const Reader& r, const std::filesystem::path& base_dir) {
  r.expect_map(root, "",
               {"name", "frame", "area", "terrain", "start", "goal", "altitude_band_m", "obstacles", "obstacles_from",
                "vehicle", "wind", "weights", "planner", "task_samples_per_segment"});
  Mission m;
  Context c{r, base_dir, Frame::enu, std::nullopt, 0.0};
  r.optional(root, "", "name", [&](const auto& n, const auto& p) { m.name = r.text(n, p); });
  r.optional(root, "", "frame", [&](const YAML::Node& n, const std::string& p) {
    const std::string f = r.text(n, p);
    if (f != "geodetic" && f != "enu") r.fail(n, p, "expected geodetic or enu, got '" + f + "'");
    c.frame = f == "geodetic" ? Frame::geodetic : Frame::enu;
  });
  m.frame = c.frame;
  read_area(c, root, m);
  m.geo = c.geo;
  read_terrain(c, root, m);
  m.start = read_endpoint(c, root, "start", m);
  m.goal = read_endpoint(c, root, "goal", m);
  r.optional(root, "", "altitude_band_m", [&](const YAML::Node& n, const std::string& p) {
    const auto band = r.numbers(n, p, 2);
    if (band[0] < 0 || band[1] <= band[0] || band[1] > limits::kMaxHeightM)
      r.fail(n, p, "expected [z_min, z_max] with 0 <= z_min < z_max <= 10000");
    m.band = {band[0], band[1]};
  });
  read_obstacles(c, root, m);
  read_obstacle_files(c, root, m);
  read_vehicle(r, root, m);
  read_wind(r, root, m);
  read_weights(r, root, m);
  read_planner(r, root, m);
  r.optional(root, "", "task_samples_per_segment", [&](const auto& n, const auto& p) {
    m.planner.task_samples_per_segment = static_cast<int>(r.integer(n, p, 1, 1000));
  });
  return m;
}

}  // namespace

std::optional<std::string> planner_budget_problem(const PlannerSettings& s) {
  if (s.islands < 1 || s.islands > limits::kMaxIslands) return "islands: expected 1..256";
  const double bytes = limits::swarm_bytes(s.islands, s.particles, s.waypoints > 0 ? s.waypoints : 64);
  if (bytes > limits::kMaxSwarmBytes) {
    std::ostringstream msg;
    msg << s.islands << " islands x " << s.particles << " particles x " << s.waypoints << " waypoints need about "
        << static_cast<long>(bytes / (1 << 20)) << " MiB of swarm memory; the limit is "
        << static_cast<long>(limits::kMaxSwarmBytes / (1 << 20)) << " MiB";
    return msg.str();
  }
  return std::nullopt;
}

std::optional<std::string> world_limits_problem(const world::World& w) {
  namespace L = limits;
  const auto& a = w.area;
  const auto bad = [](double v, double lo, double hi) { return !(v >= lo && v <= hi); };
  if (bad(a.width_m - a.x_min_m, 0.01, L::kMaxAreaExtentM) || bad(a.depth_m - a.y_min_m, 0.01, L::kMaxAreaExtentM) ||
      bad(a.x_min_m, -L::kMaxCoordinateM, L::kMaxCoordinateM) ||
      bad(a.y_min_m, -L::kMaxCoordinateM, L::kMaxCoordinateM))
    return "area: expected a positive extent of at most 50 km a side";
  if (bad(a.height_m, 1e-3, L::kMaxHeightM)) return "area.height_m: expected 0 to 10000 m";
  if (a.polygon.size() > L::kMaxPolygonVertices) return "area polygon: more than 1024 vertices";
  if (a.is_polygon())
    if (const auto why = geometry::simple_polygon_problem(a.polygon)) return "area polygon: " + *why;
  const auto& t = w.terrain;
  if (t.is_flat() ? bad(t.flat_height(), 2 * L::kMinElevationM - L::kMaxElevationM, 2 * L::kMaxElevationM)
                  : std::any_of(t.elevation_grid().z.begin(), t.elevation_grid().z.end(), [&](double z) {
                      return bad(z, 2 * L::kMinElevationM - L::kMaxElevationM, 2 * L::kMaxElevationM);
                    }))
    return "terrain: an elevation outside -1000..10000 m AMSL";
  if (w.obstacles.size() > L::kMaxObstacles) return "obstacles: more than 100000";
  for (const auto& c : w.obstacles)
    if (bad(c.radius, 1e-9, L::kMaxObstacleRadiusM) || bad(c.height, 1e-9, L::kMaxHeightM) ||
        bad(c.severity, 0, L::kMaxSeverity) || bad(c.center.x(), -L::kMaxCoordinateM, L::kMaxCoordinateM) ||
        bad(c.center.y(), -L::kMaxCoordinateM, L::kMaxCoordinateM))
      return "obstacle '" + c.id.substr(0, 64) + "': radius, height, severity or position outside its range";
  if (w.obstacles.size() + w.prisms.size() > L::kMaxObstacles) return "obstacles: more than 100000";
  for (const auto& p : w.prisms) {
    if (p.footprint.size() > L::kMaxPolygonVertices) return "prism '" + p.id.substr(0, 64) + "': over 1024 corners";
    if (bad(p.height, 1e-9, L::kMaxHeightM) || bad(p.severity, 0, L::kMaxSeverity) ||
        bad(p.buffer_m, 0, L::kMaxSafetyRadiusM) ||
        std::any_of(p.footprint.begin(), p.footprint.end(),
                    [&](const Vec2& v) { return !(v.cwiseAbs().maxCoeff() <= L::kMaxCoordinateM); }))
      return "prism '" + p.id.substr(0, 64) + "': height, severity or a corner outside its range";
    if (const auto why = geometry::simple_polygon_problem(p.footprint))
      return "prism '" + p.id.substr(0, 64) + "': " + *why;
  }
  return std::nullopt;
}

namespace {
// The momentum model's keys, the speed limits and the wind (mission-file.md).
std::optional<std::string> vehicle_limits_problem(const Vehicle& v, const Wind& wind) {
  namespace L = limits;
  const auto bad = [](double x, double lo, double hi) { return !(x >= lo && x <= hi); };
  const auto& e = v.energy;
  const auto& mo = e.momentum;
  if (bad(v.accel_max_mps2, L::kMinAccelMps2, 9.81) || v.accel_max_mps2 >= 9.81)
    return "vehicle.accel_max_mps2: expected 0.001 up to, not including, 9.81 m/s^2";
  if (bad(v.climb_max_mps, L::kMinRateMps, L::kMaxSpeedMps) || bad(v.descent_max_mps, L::kMinRateMps, L::kMaxSpeedMps))
    return "vehicle.climb_max_mps and descent_max_mps: expected 0.01 to 50 m/s";
  if (bad(v.airspeed_max_mps, L::kMinSpeedMps, L::kMaxAirspeedMps))
    return "vehicle.airspeed_max_mps: expected 0.1 to 100 m/s";
  if (bad(v.warn_clearance_m, 0, L::kMaxSafetyRadiusM) || bad(v.wp_radius_m, 0, L::kMaxSafetyRadiusM) ||
      bad(v.acceptance_radius_m, 0, L::kMaxSafetyRadiusM))
    return "vehicle.warn_clearance_m, wp_radius_m and acceptance_radius_m: expected 0 to 100 m";
  if (v.speed_range && (bad(v.speed_range->min_mps, L::kMinSpeedMps, v.speed_range->max_mps) ||
                        bad(v.speed_range->max_mps, v.speed_range->min_mps, v.airspeed_max_mps)))
    return "vehicle.speed_range_mps: expected 0.1 <= v_min <= v_max <= airspeed_max_mps";
  if (bad(e.reserve, 0, 1) || e.reserve >= 1) return "vehicle.energy.reserve: expected [0, 1)";
  if (bad(wind.speed_mps, 0, L::kMaxAirspeedMps) || bad(wind.from_deg, 0, 360))
    return "wind: expected speed_mps 0 to 100 and from_deg 0 to 360";
  if (e.model == EnergyModelKind::paper) {
    if (v.speed_range) return "vehicle.speed_range_mps: needs model: momentum";
    if (wind.speed_mps != 0) return "wind: needs model: momentum";
    return std::nullopt;
  }
  if (bad(mo.mass_kg, L::kMinPhysicalValue, L::kMaxMassKg) || mo.rotors < 1 || mo.rotors > L::kMaxRotors ||
      bad(mo.rotor_radius_m, L::kMinPhysicalValue, L::kMaxRotorRadiusM) || bad(mo.drag_area_m2, 0, L::kMaxDragAreaM2) ||
      bad(mo.profile_power_w, 0, L::kMaxPowerW) || bad(mo.tip_speed_mps, L::kMinPhysicalValue, L::kMaxTipSpeedMps) ||
      bad(mo.induced_factor, 0, L::kMaxInducedFactor) || bad(mo.hover_power_w, 0, L::kMaxPowerW) ||
      bad(mo.avionics_w, 0, L::kMaxPowerW) || bad(mo.air_density, L::kMinPhysicalValue, L::kMaxAirDensity))
    return "vehicle.energy: a momentum-model value outside its range";
  const double eta = cost::momentum_efficiency(mo);
  if (!(eta > 0 && eta <= 1)) return "vehicle.energy: the rotor efficiency eta is outside (0, 1]";
  return std::nullopt;
}
}  // namespace

std::optional<std::string> limits_problem(const Mission& m) {
  namespace L = limits;
  if (auto why = world_limits_problem(m.world)) return why;
  const auto bad = [](double v, double lo, double hi) { return !(v >= lo && v <= hi); };
  const auto& v = m.vehicle;
  const auto& e = v.energy;
  if (bad(v.safety_radius_m, 0, L::kMaxSafetyRadiusM)) return "vehicle.safety_radius_m: expected 0 to 100 m";
  if (bad(v.cruise_speed_mps, L::kMinSpeedMps, L::kMaxSpeedMps)) return "vehicle.cruise_speed_mps: expected 0.1 to 50";
  if (bad(e.dt_s, L::kMinDtS, L::kMaxDtS)) return "vehicle.energy.dt_s: expected 0.001 to 10 s";
  if (bad(e.p_hover_w, 0, L::kMaxPowerW) || bad(e.alpha, 0, L::kMaxPowerCoefficient) ||
      bad(e.beta, 0, L::kMaxPowerCoefficient) || bad(e.e_max_j, 1, L::kMaxBatteryJ))
    return "vehicle.energy: a value outside its range";
  if (auto why = vehicle_limits_problem(v, m.wind)) return why;
  for (double w : {m.weights.range, m.weights.safe, m.weights.task, m.weights.energy})
    if (bad(w, 0, L::kMaxWeight)) return "weights: expected 0 to 1e9";
  if (bad(m.band.min_m, 0, L::kMaxHeightM) || bad(m.band.max_m, m.band.min_m, L::kMaxHeightM) ||
      m.band.max_m <= m.band.min_m)
    return "altitude band: expected 0 <= z_min < z_max <= 10000";
  if (bad(m.planner.deadline_s, 1e-3, L::kMaxDeadlineS)) return "planner.deadline_s: expected 0.001 to 86400 s";
  for (const Vec3& p : {m.start, m.goal})
    if (!p.allFinite()) return "start and goal must be finite";
  return planner_budget_problem(m.planner);
}

std::string describe_position(const Mission& m, const Vec3& p) {
  std::ostringstream where;
  if (m.frame == Frame::geodetic && m.geo) {
    const auto g = m.geo->to_geodetic(p);
    // Degrees to 1e-9 (0.1 mm), heights to 0.1 mm: enough to tell any two apart.
    const auto deg = [](double v) { return io::number_text(std::round(v * 1e9) / 1e9); };
    const auto m4 = [](double v) { return io::number_text(std::round(v * 1e4) / 1e4); };
    where << "(lat " << deg(g.lat_deg) << ", lon " << deg(g.lon_deg) << ", "
          << m4(p.z() - m.world.terrain.height_at(p.x(), p.y())) << " m above the terrain)";
  } else {
    const auto m4 = [](double v) { return io::number_text(std::round(v * 1e4) / 1e4); };
    where << "(" << m4(p.x()) << ", " << m4(p.y()) << ", " << m4(p.z()) << ")";
  }
  return where.str();
}

void validate_mission(const Mission& m, const std::string& origin) {
  const auto fail = [&](const std::string& what) { throw MissionError(origin + ": " + what); };
  if (const auto why = limits_problem(m)) fail(*why);
  const auto& area = m.world.area;
  const double r_safe = m.vehicle.safety_radius_m;
  for (const auto& [key, p] : {std::pair{"start", m.start}, std::pair{"goal", m.goal}}) {
    const std::string where = describe_position(m, p);
    if (!area.contains_xy(p.x(), p.y()))
      fail(std::string(key) + ": " + where + " is outside the area" + (area.is_polygon() ? " polygon" : ""));
    if (p.z() < 0 || p.z() > area.height_m) {
      std::ostringstream msg;
      msg << key << ": " << where << " is at z = " << io::number_text(p.z())
          << " m, outside the box's altitude range [0, " << io::number_text(area.height_m)
          << "] (area.height_m, from ref_alt_m)";
      fail(msg.str());
    }
    // On the safety circle counts too: every check wants clearance > 0, so
    // no path could end there (issue 28: accepted, then "no route exists").
    for (const world::Cylinder& c : m.world.obstacles) {
      const double d = (p.head<2>() - c.center).norm();
      if (d <= c.radius + r_safe && p.z() < c.top_z() + r_safe)
        fail(std::string(key) + ": " + where + (d < c.radius + r_safe ? " is inside" : " is exactly on") +
             " the safety circle of obstacle '" + c.id + "' (" + io::number_text(c.radius + r_safe) +
             " m, r + r_safe, from its centre, under its top + r_safe): no path can keep clear of it there; move it "
             "out");
    }
    for (const world::Prism& b : m.world.prisms)
      if (world::segment_signed_distance(b, p, p) <= r_safe)
        fail(std::string(key) + ": " + where + " is within the safety radius (" + io::number_text(r_safe) +
             " m) of building '" + b.id + "': no path can keep clear of it there; move it out");
    if (key[0] == 'g' && (m.goal - m.start).norm() < 0.01)
      fail("goal: " + where + " is the start: a path from a point to itself is nothing to plan");
  }
  if (const auto why = planner_budget_problem(m.planner)) fail("planner: " + *why);
}

namespace {

// Counts the values of a YAML text as the parser meets them, before
// yaml-cpp builds any node: memory grows with the node count (a few hundred
// bytes each), so a text is refused before it is built (issue 18).
class NodeBudget final : public YAML::EventHandler {
 public:
  struct Exceeded {
    YAML::Mark mark;
  };
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { count(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnMapEnd() override {}

 private:
  void count(const YAML::Mark& m) {
    if (++nodes_ > limits::kMaxYamlNodes) throw Exceeded{m};
  }
  std::size_t nodes_ = 0;
};

void check_node_budget(const std::string& yaml_text, const std::string& origin) {
  std::istringstream in(yaml_text);
  YAML::Parser parser(in);
  NodeBudget budget;
  try {
    while (parser.HandleNextDocument(budget)) {
    }
  } catch (const NodeBudget::Exceeded& e) {
    throw MissionError(origin + ":" + std::to_string(e.mark.line + 1) + ": more than " +
                       std::to_string(limits::kMaxYamlNodes) +
                       " YAML values in one mission; give large obstacle sets as a file in obstacles_from "
                       "(CSV, GeoPackage, KML, GeoJSON)");
  }
}

}  // namespace

Mission load_mission_text(const std::string& yaml_text, const std::string& origin) {
  const Reader reader(origin);
  YAML::Node root;
  try {
    check_node_budget(yaml_text, origin);
    const auto documents = YAML::LoadAll(yaml_text);
    if (documents.size() != 1)
      throw MissionError(origin + ": expected exactly one YAML document, found " + std::to_string(documents.size()));
    root = documents.front();
  } catch (const YAML::Exception& e) {
    throw MissionError(origin + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  try {
    Mission m = read_mission(root, reader, std::filesystem::path(origin).parent_path());
    validate_mission(m, origin);
    return m;
  } catch (const YAML::Exception& e) {  // a type yaml-cpp could not convert
    throw MissionError(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

std::string read_regular_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw MissionError(path + ": no such file");
  // A FIFO or a device would block or never end: only regular files.
  if (!std::filesystem::is_regular_file(status)) throw MissionError(path + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw MissionError(path + ": cannot be read");
  if (size > max_bytes)
    throw MissionError(path + ": is " + std::to_string(size >> 20) + " MiB; expected at most " +
                       std::to_string(max_bytes >> 20) + " MiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MissionError(path + ": cannot be opened");
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in) throw MissionError(path + ": cannot be read");
  return text;
}

Mission load_mission_file(const std::string& path) {
  return load_mission_text(read_regular_file(path, limits::kMaxMissionFileBytes), path);
}

}  // namespace uavplan::mission
