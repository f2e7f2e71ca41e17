// The world beside the area: the terrain (flat, an ESRI grid, a DEM), the
// start and goal above it, and the obstacles (listed, or from GIS files).
#include <cmath>
#include <filesystem>
#include <optional>

#include "uavplan/geodata/geodata.hpp"
#include "uavplan/geometry/polygon.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"
#include "yaml_reader.hpp"

namespace uavplan::mission::reading {

namespace {

// A DEM without area.ref_alt_m: the frame's zero is the ground at the
// origin (the area's south-west corner), as the DEM gives it, and the
// summary says so. (Its zero at sea level put a field at 121 m out of its
// 30 m box, with no hint, issue 31.)
void take_ref_alt_from(Context& c, world::ElevationGrid& grid, Mission& m) {
  const double ground = world::Terrain::grid(grid).height_at(0, 0);  // ENU z with ref_alt 0: AMSL
  for (double& z : grid.z) z -= ground;
  c.ref_alt = ground;
  c.geo.emplace(c.geo->origin_lat_deg(), c.geo->origin_lon_deg(), ground);
  m.geo = c.geo;
  m.notes.push_back("area.ref_alt_m not given: " + io::number_text(std::round(ground * 100) / 100) +
                    " m AMSL, the DEM's ground at the area's south-west corner");
}

}  // namespace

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
    world::ElevationGrid grid;
    try {
      grid = geodata::read_dem(file.string(), *c.geo, m.world.area, limits::kMaxTerrainCells);
    } catch (const std::exception& e) {
      r.fail(terrain["dem"], "terrain.dem", e.what());
    }
    if (!c.ref_alt_given) take_ref_alt_from(c, grid, m);
    m.world.terrain = world::Terrain::grid(std::move(grid));
    return;
  }
  if (terrain["flat_m"]) {
    m.world.terrain =
        world::Terrain::flat(r.value(terrain["flat_m"], "terrain.flat_m", parameter("terrain.flat_m")) - c.ref_alt);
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
  if (x_lo > a.x_min_m + eps || y_lo > a.y_min_m + eps || x_hi < a.x_max_m - eps || y_hi < a.y_max_m - eps) {
    using io::number_text;
    std::ostringstream msg;
    msg << "the grid covers x [" << number_text(x_lo) << ", " << number_text(x_hi) << "], y [" << number_text(y_lo)
        << ", " << number_text(y_hi) << "] but must cover the area x [" << number_text(a.x_min_m) << ", "
        << number_text(a.x_max_m) << "], y [" << number_text(a.y_min_m) << ", " << number_text(a.y_max_m) << "]";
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
  const std::string path = std::string(key) + ".agl_m";
  const YAML::Node agl_node = r.required(node, key, "agl_m");
  // On the ground counts too: Eq. 14 makes h <= 0 infinite, so no path from
  // there could ever be feasible.
  if (r.number(agl_node, path) <= 0)
    r.fail(agl_node, path, "is on or below the terrain (expected agl_m > 0)",
           key[0] == 's' ? ErrorKind::start_occupied : ErrorKind::goal_occupied);
  const double agl = r.value(agl_node, path, parameter(path));
  return {xy.x(), xy.y(), m.world.terrain.height_at(xy.x(), xy.y()) + agl};
}

// A text key of the table (kTextParameters): a name within its length, or one of its words.
std::string text_value(const Reader& r, const YAML::Node& node, const std::string& path, const TextParameter& p) {
  const std::string v = r.text(node, path);
  if (p.max_bytes == 0) {
    for (const auto word : p.words)
      if (!word.empty() && v == word) return v;
    r.fail(node, path, "expected " + std::string(p.limits) + ", got '" + Reader::shown(v) + "'");
  }
  if (v.empty() || v.size() > p.max_bytes) r.fail(node, path, "expected " + std::string(p.limits));
  return v;
}

// obstacles_from.columns: the headers a spreadsheet gives its trees' id,
// radius or diameter, height and position (any of them; the others keep
// the default names). Read before the file, so that a key is checked first.
geodata::ObstacleColumns read_columns(const Reader& r, const YAML::Node& node, const std::string& path) {
  geodata::ObstacleColumns columns;
  const std::pair<const char*, std::string*> keys[] = {{"id", &columns.id},
                                                       {"radius_m", &columns.radius_m},
                                                       {"diameter_m", &columns.diameter_m},
                                                       {"height_m", &columns.height_m},
                                                       {"lat", &columns.lat},
                                                       {"lon", &columns.lon}};
  std::vector<std::string> allowed;
  for (const auto& [key, into] : keys) allowed.emplace_back(key);
  r.expect_map(node, path, allowed);
  for (const auto& [key, into] : keys)
    r.optional(node, path, key, [&, into = into, key = key](const YAML::Node& n, const std::string& p) {
      *into = text_value(r, n, p, text_parameter(std::string("obstacles_from.columns.") + key));
    });
  if (!columns.radius_m.empty() && !columns.diameter_m.empty())
    r.fail(node["diameter_m"], path + ".diameter_m", "give radius_m or diameter_m, not both");
  return columns;
}

namespace {

// Trees and buildings wholly outside the area are in no flight's way; so
// many of them in a file is likelier a mistake (another field's survey,
// lat and lon swapped, a tree typed 1 km off) than a fact: said in a note
// (the summary, result.json, the report), never refused.
void note_obstacles_outside(Mission& m) {
  const auto& area = m.world.area;
  const geometry::Polygon outline = area.outline();
  std::vector<std::string> outside;
  for (const auto& c : m.world.obstacles)
    if (geometry::distance_outside(outline, c.center) > c.radius) outside.push_back(c.id);
  for (const auto& b : m.world.prisms) {
    if (b.no_fly || area.contains_xy(b.footprint[0].x(), b.footprint[0].y()) ||
        geometry::contains(b.footprint, outline[0]))
      continue;
    bool meets = false;
    for (std::size_t i = 0; i < outline.size() && !meets; ++i)
      meets = world::footprint_distance(b.footprint, outline[i], outline[(i + 1) % outline.size()]) == 0;
    if (!meets) outside.push_back(b.id);
  }
  if (outside.empty()) return;
  std::string ids;
  for (std::size_t i = 0; i < outside.size() && i < 3; ++i)
    ids += (i ? ", '" : "'") + io::printable(outside[i].substr(0, 64)) + "'";
  if (outside.size() > 3) ids += " and " + std::to_string(outside.size() - 3) + " more";
  m.notes.push_back(std::to_string(outside.size()) + (outside.size() == 1 ? " obstacle lies" : " obstacles lie") +
                    " wholly outside the area (" + ids + "): no flight comes near, so " +
                    (outside.size() == 1 ? "it changes" : "they change") +
                    " nothing; is the position right (lat and lon swapped, another field's file)?");
}

// Obstacles that took the source's radius_m or height_m for an empty cell
// (a tree the survey did not measure): planned with the default, and said.
void note_blank_cells(Mission& m, const geodata::ObstacleSource& source, const geodata::Obstacles& found) {
  const std::size_t count = found.cylinders.size() + found.prisms.size();
  const auto note = [&](const std::vector<std::string>& blank, const char* key, const std::optional<double>& value) {
    if (blank.empty() || !value) return;
    std::string ids;
    for (std::size_t i = 0; i < blank.size() && i < 3; ++i)
      ids += (i ? ", '" : "'") + io::printable(blank[i].substr(0, 64)) + "'";
    if (blank.size() > 3) ids += " and " + std::to_string(blank.size() - 3) + " more";
    const bool one = blank.size() == 1;
    m.notes.push_back(io::printable(std::filesystem::path(source.file).filename().string()) + ": " +
                      std::to_string(blank.size()) + " of " + std::to_string(count) + " obstacles " +
                      (one ? "has" : "have") + " an empty " + key + " cell (" + ids +
                      "): planned with obstacles_from's " + key + " (" + io::number_text(*value) + " m); is that " +
                      (one ? "its" : "their") + " size?");
  };
  note(found.blank_radius, "radius_m", source.radius_m);
  note(found.blank_height, "height_m", source.height_m);
}

// obstacles_from: one {file, columns, decimal, radius_m, height_m, severity} or a list of them.
void read_obstacle_sources(const Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const auto sources = geodata_sources(c, root, "obstacles_from");
  if (sources.empty()) return;
  std::set<std::string> ids;
  for (const auto& o : m.world.obstacles) ids.insert(o.id);
  for (const auto& o : m.world.prisms) ids.insert(o.id);
  for (const auto& [node, path] : sources) {
    r.expect_map(node, path, {"file", "columns", "decimal", "radius_m", "height_m", "severity", "allow_empty"});
    geodata::ObstacleSource source;
    source.xy_metres = c.frame == Frame::enu;
    r.optional(node, path, "columns",
               [&](const YAML::Node& n, const std::string& p) { source.columns = read_columns(r, n, p); });
    r.optional(node, path, "decimal", [&](const YAML::Node& n, const std::string& p) {
      source.decimal_comma = text_value(r, n, p, text_parameter("obstacles_from.decimal")) == "comma";
    });
    std::filesystem::path file = r.text(r.required(node, path, "file"), path + ".file");
    if (file.is_relative()) file = c.base_dir / file;
    source.file = file.string();
    m.input_files.push_back(source.file);
    const auto read = [&](const char* key, auto& into) {
      r.optional(node, path, key, [&](const YAML::Node& n, const std::string& p) {
        into = r.value(n, p, parameter(std::string("obstacles_from.") + key));
      });
    };
    read("radius_m", source.radius_m);
    read("height_m", source.height_m);
    read("severity", source.severity);
    r.optional(node, path, "allow_empty", [&](const auto& n, const auto& p) { source.allow_empty = r.boolean(n, p); });
    geodata::Obstacles found;
    try {
      found = geodata::read_obstacles(source, *c.geo,
                                      limits::kMaxObstacles - m.world.obstacles.size() - m.world.prisms.size());
    } catch (const geodata::ColumnError& e) {
      const std::string key = e.key.substr(e.key.find('.') + 1);
      r.fail(node["columns"][key] ? node["columns"][key] : node, path + "." + e.key, e.what());
    } catch (const std::exception& e) {
      r.fail(node, path, e.what());
    }
    note_blank_cells(m, source, found);
    for (auto& cyl : found.cylinders) {
      if (!ids.insert(cyl.id).second) r.fail(node, path, "obstacle id '" + cyl.id.substr(0, 64) + "' is used twice");
      m.world.obstacles.push_back(std::move(cyl));
    }
    for (auto& prism : found.prisms) {
      if (!ids.insert(prism.id).second)
        r.fail(node, path, "obstacle id '" + prism.id.substr(0, 64) + "' is used twice");
      m.world.prisms.push_back(std::move(prism));
    }
  }
  m.world.settle_obstacles_on_terrain();
}

}  // namespace

void read_obstacle_files(const Context& c, const YAML::Node& root, Mission& m) {
  read_obstacle_sources(c, root, m);
  note_obstacles_outside(m);  // the listed obstacles and those of the files
}

// One building of the obstacles list: {id, corners: [[lat, lon], ...] (or
// polygon_m: [[x, y], ...] in an enu mission), height_m, severity}
// (docs/prisms.md). Returns its id.
geometry::Polygon read_footprint(const Context& c, const YAML::Node& node, const std::string& p, const char* key) {
  const Reader& r = c.r;
  geometry::Polygon footprint;
  const YAML::Node corners = r.required(node, p, key);
  const std::string at = p + "." + key;
  if (!corners.IsSequence() || corners.size() < 3 || corners.size() > limits::kMaxPolygonVertices)
    r.fail(corners, at, "expected a list of 3 to 1024 corners");
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const std::string corner = at + "[" + std::to_string(k) + "]";
    const auto v = r.numbers(corners[k], corner, 2);
    if (c.frame == Frame::geodetic) {
      if (!(std::abs(v[0]) <= 90 && std::abs(v[1]) <= 180))
        r.fail(corners[k], corner, "expected [lat, lon] in degrees");
      if (!(c.geo->distance_m(v[0], v[1]) <= limits::kMaxGeodeticDistanceM))
        r.fail(corners[k], corner, "is more than 141 km from the area");
      footprint.push_back(c.geo->to_enu(v[0], v[1]));
    } else {
      footprint.emplace_back(v[0], v[1]);
    }
    if (!parameter("obstacles[].x").range.contains(footprint.back().x()) ||
        !parameter("obstacles[].y").range.contains(footprint.back().y()))
      r.fail(corners[k], corner, "is more than 100 km from the area");
  }
  if (const auto why = geometry::simple_polygon_problem(footprint)) r.fail(corners, at, *why);
  return world::normalized_footprint(std::move(footprint));
}

std::string read_prism(const Context& c, const YAML::Node& node, const std::string& p, std::size_t i, Mission& m) {
  const Reader& r = c.r;
  const char* key = c.frame == Frame::geodetic ? "corners" : "polygon_m";
  r.expect_map(node, p, {"id", key, "height_m", "severity"});
  world::Prism prism;
  prism.id = node["id"] ? r.text(node["id"], p + ".id") : "obstacle-" + std::to_string(i + 1);
  prism.footprint = read_footprint(c, node, p, key);
  prism.height = r.value(r.required(node, p, "height_m"), p + ".height_m", parameter("obstacles[].height_m"));
  r.optional(node, p, "severity", [&](const YAML::Node& n, const std::string& q) {
    prism.severity = r.value(n, q, parameter("obstacles[].severity"));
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
    if (node.IsMap() && (node["corners"] || node["polygon_m"])) {
      if (!ids.insert(read_prism(c, node, p, i, m)).second)
        r.fail(node, p + ".id", "obstacle id '" + m.world.prisms.back().id + "' is used twice");
      continue;
    }
    // (A tree's keys; corners or polygon_m make it a building, above.)
    if (c.frame == Frame::geodetic)
      r.expect_map(node, p, {"id", "lat", "lon", "radius_m", "height_m", "severity", "corners"});
    else
      r.expect_map(node, p, {"id", "x", "y", "radius_m", "height_m", "severity", "polygon_m"});
    world::Cylinder cyl;
    cyl.id = node["id"] ? r.text(node["id"], p + ".id") : "obstacle-" + std::to_string(i + 1);
    if (!ids.insert(cyl.id).second) r.fail(node, p + ".id", "obstacle id '" + cyl.id + "' is used twice");
    cyl.center = read_position(c, node, p);
    cyl.radius = r.value(r.required(node, p, "radius_m"), p + ".radius_m", parameter("obstacles[].radius_m"));
    cyl.height = r.value(r.required(node, p, "height_m"), p + ".height_m", parameter("obstacles[].height_m"));
    if (!parameter("obstacles[].x").range.contains(cyl.center.x()) ||
        !parameter("obstacles[].y").range.contains(cyl.center.y()))
      r.fail(node, p, "is more than 100 km from the area");
    r.optional(node, p, "severity", [&](const YAML::Node& n, const std::string& q) {
      cyl.severity = r.value(n, q, parameter("obstacles[].severity"));
    });
    m.world.obstacles.push_back(std::move(cyl));
  }
  m.world.settle_obstacles_on_terrain();
}

}  // namespace uavplan::mission::reading
