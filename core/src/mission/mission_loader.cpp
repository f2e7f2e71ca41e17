#include "uavplan/mission/mission_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/planner.hpp"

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
  void expect_map(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!node.IsMap()) fail(node, path, "expected a mapping");
    for (const auto& kv : node) {
      const auto key = kv.first.as<std::string>();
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
      fail(node, path, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(node, path, "expected a finite number, got '" + node.Scalar() + "'");
    return v;
  }

  double non_negative(const YAML::Node& node, const std::string& path) const {
    const double v = number(node, path);
    if (v < 0) fail(node, path, "expected a non-negative number, got " + node.Scalar());
    return v;
  }

  double positive(const YAML::Node& node, const std::string& path) const {
    const double v = number(node, path);
    if (v <= 0) fail(node, path, "expected a positive number, got " + node.Scalar());
    return v;
  }

  long long integer(const YAML::Node& node, const std::string& path, long long lo, long long hi) const {
    const double v = number(node, path);
    if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail(node, path,
           "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + node.Scalar());
    return static_cast<long long>(v);
  }

  std::string text(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a string");
    return node.Scalar();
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
    return c.geo->to_enu(lat, lon);
  }
  return {c.r.number(c.r.required(node, path, "x"), path + ".x"),
          c.r.number(c.r.required(node, path, "y"), path + ".y")};
}

void read_area(Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const YAML::Node area = r.required(root, "", "area");
  if (c.frame == Frame::geodetic)
    r.expect_map(area, "area", {"corners", "ref_alt_m", "height_m"});
  else
    r.expect_map(area, "area", {"size_m", "ref_alt_m", "height_m"});
  r.optional(area, "area", "ref_alt_m", [&](const YAML::Node& n, const std::string& p) { c.ref_alt = r.number(n, p); });
  m.world.area.height_m = r.positive(r.required(area, "area", "height_m"), "area.height_m");

  if (c.frame == Frame::enu) {
    const YAML::Node size = r.required(area, "area", "size_m");
    const auto wd = r.numbers(size, "area.size_m", 2);
    if (wd[0] <= 0 || wd[1] <= 0) r.fail(size, "area.size_m", "expected a positive width and depth");
    m.world.area.width_m = wd[0];
    m.world.area.depth_m = wd[1];
    return;
  }
  const YAML::Node corners = r.required(area, "area", "corners");
  if (!corners.IsSequence() || (corners.size() != 2 && corners.size() != 4))
    r.fail(corners, "area.corners", "expected 2 opposite or 4 corners, each [lat, lon]");
  std::vector<std::pair<double, double>> latlon;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const std::string p = "area.corners[" + std::to_string(i) + "]";
    const auto v = r.numbers(corners[i], p, 2);
    if (std::abs(v[0]) > 90 || std::abs(v[1]) > 180) r.fail(corners[i], p, "expected [lat, lon] in degrees");
    latlon.emplace_back(v[0], v[1]);
  }
  double lat0 = 90, lon0 = 180;
  for (const auto& [lat, lon] : latlon) {
    lat0 = std::min(lat0, lat);
    lon0 = std::min(lon0, lon);
  }
  c.geo.emplace(lat0, lon0, c.ref_alt);
  double width = 0, depth = 0;
  for (const auto& [lat, lon] : latlon) {
    const Vec2 e = c.geo->to_enu(lat, lon);
    width = std::max(width, e.x());
    depth = std::max(depth, e.y());
  }
  if (width <= 0.01 || depth <= 0.01)
    r.fail(corners, "area.corners", "the corners do not span an area (width and depth must be positive)");
  m.world.area.width_m = width;
  m.world.area.depth_m = depth;
}

void read_terrain(Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  m.world.terrain = world::Terrain::flat(0);  // default: flat at ref_alt_m
  const YAML::Node terrain = root["terrain"];
  if (!terrain) return;
  r.expect_map(terrain, "terrain", {"flat_m", "grid"});
  if (terrain["flat_m"] && terrain["grid"]) r.fail(terrain, "terrain", "expected one of flat_m or grid, not both");
  if (terrain["flat_m"]) {
    m.world.terrain = world::Terrain::flat(r.number(terrain["flat_m"], "terrain.flat_m") - c.ref_alt);
    return;
  }
  if (!terrain["grid"]) r.fail(terrain, "terrain", "expected flat_m or grid");
  std::filesystem::path file = r.text(terrain["grid"], "terrain.grid");
  if (file.is_relative()) file = c.base_dir / file;
  world::ElevationGrid grid;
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
  if (x_lo > eps || y_lo > eps || x_hi < a.width_m - eps || y_hi < a.depth_m - eps) {
    std::ostringstream msg;
    msg << "the grid covers x [" << x_lo << ", " << x_hi << "], y [" << y_lo << ", " << y_hi
        << "] but must cover the area x [0, " << a.width_m << "], y [0, " << a.depth_m << "]";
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
  const double agl = r.number(r.required(node, key, "agl_m"), std::string(key) + ".agl_m");
  // On the ground counts too: Eq. 14 makes h <= 0 infinite, so no path from
  // there could ever be feasible.
  if (agl <= 0) r.fail(node["agl_m"], std::string(key) + ".agl_m", "is on or below the terrain (expected agl_m > 0)");
  return {xy.x(), xy.y(), m.world.terrain.height_at(xy.x(), xy.y()) + agl};
}

void read_obstacles(const Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const YAML::Node list = root["obstacles"];
  if (!list || list.IsNull()) return;
  if (!list.IsSequence()) r.fail(list, "obstacles", "expected a list of obstacles");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node node = list[i];
    const std::string p = "obstacles[" + std::to_string(i) + "]";
    if (c.frame == Frame::geodetic)
      r.expect_map(node, p, {"id", "lat", "lon", "radius_m", "height_m", "severity"});
    else
      r.expect_map(node, p, {"id", "x", "y", "radius_m", "height_m", "severity"});
    world::Cylinder cyl;
    cyl.id = node["id"] ? r.text(node["id"], p + ".id") : "obstacle-" + std::to_string(i + 1);
    if (!ids.insert(cyl.id).second) r.fail(node, p + ".id", "obstacle id '" + cyl.id + "' is used twice");
    cyl.center = read_position(c, node, p);
    cyl.radius = r.positive(r.required(node, p, "radius_m"), p + ".radius_m");
    cyl.height = r.positive(r.required(node, p, "height_m"), p + ".height_m");
    r.optional(node, p, "severity",
               [&](const YAML::Node& n, const std::string& q) { cyl.severity = r.non_negative(n, q); });
    m.world.obstacles.push_back(std::move(cyl));
  }
  m.world.settle_obstacles_on_terrain();
}

void read_vehicle(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node v = root["vehicle"];
  if (!v) return;
  r.expect_map(v, "vehicle", {"safety_radius_m", "cruise_speed_mps", "energy"});
  auto& veh = m.vehicle;
  r.optional(v, "vehicle", "safety_radius_m",
             [&](const auto& n, const auto& p) { veh.safety_radius_m = r.non_negative(n, p); });
  r.optional(v, "vehicle", "cruise_speed_mps",
             [&](const auto& n, const auto& p) { veh.cruise_speed_mps = r.positive(n, p); });
  r.optional(v, "vehicle", "energy", [&](const YAML::Node& e, const std::string& p) {
    r.expect_map(e, p, {"p_hover_w", "alpha", "beta", "e_max_j", "dt_s"});
    auto& en = veh.energy;
    r.optional(e, p, "p_hover_w", [&](const auto& n, const auto& q) { en.p_hover_w = r.non_negative(n, q); });
    r.optional(e, p, "alpha", [&](const auto& n, const auto& q) { en.alpha = r.non_negative(n, q); });
    r.optional(e, p, "beta", [&](const auto& n, const auto& q) { en.beta = r.non_negative(n, q); });
    r.optional(e, p, "e_max_j", [&](const auto& n, const auto& q) { en.e_max_j = r.positive(n, q); });
    r.optional(e, p, "dt_s", [&](const auto& n, const auto& q) { en.dt_s = r.positive(n, q); });
  });
}

void read_weights(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node w = root["weights"];
  if (!w) return;
  r.expect_map(w, "weights", {"range", "safe", "task", "energy"});
  r.optional(w, "weights", "range", [&](const auto& n, const auto& p) { m.weights.range = r.non_negative(n, p); });
  r.optional(w, "weights", "safe", [&](const auto& n, const auto& p) { m.weights.safe = r.non_negative(n, p); });
  r.optional(w, "weights", "task", [&](const auto& n, const auto& p) { m.weights.task = r.non_negative(n, p); });
  r.optional(w, "weights", "energy", [&](const auto& n, const auto& p) { m.weights.energy = r.non_negative(n, p); });
}

void read_planner(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node pl = root["planner"];
  if (!pl) return;
  r.expect_map(
      pl, "planner",
      {"algorithm", "waypoints", "particles", "iterations", "seed", "islands", "migration", "params", "deadline_s"});
  auto& s = m.planner;
  r.optional(pl, "planner", "algorithm", [&](const YAML::Node& n, const std::string& p) {
    s.algorithm = r.text(n, p);
    auto names = optim::algorithm_names();
    names.emplace_back(planning::kRrtStar);
    if (std::find(names.begin(), names.end(), s.algorithm) == names.end()) {
      std::string list;
      for (const auto& a : names) list += (list.empty() ? "" : ", ") + a;
      r.fail(n, p, "expected one of " + list + ", got '" + s.algorithm + "'");
    }
  });
  r.optional(pl, "planner", "waypoints",
             [&](const auto& n, const auto& p) { s.waypoints = static_cast<int>(r.integer(n, p, 1, 64)); });
  r.optional(pl, "planner", "particles",
             [&](const auto& n, const auto& p) { s.particles = static_cast<int>(r.integer(n, p, 2, 10000)); });
  r.optional(pl, "planner", "iterations",
             [&](const auto& n, const auto& p) { s.iterations = static_cast<int>(r.integer(n, p, 1, 1000000)); });
  r.optional(pl, "planner", "seed",
             [&](const auto& n, const auto& p) { s.seed = static_cast<std::uint64_t>(r.integer(n, p, 0, 1LL << 52)); });
  r.optional(pl, "planner", "islands",
             [&](const auto& n, const auto& p) { s.islands = static_cast<int>(r.integer(n, p, 1, 256)); });
  r.optional(pl, "planner", "deadline_s", [&](const auto& n, const auto& p) { s.deadline_s = r.positive(n, p); });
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
      const auto key = kv.first.as<std::string>();
      s.params[key] = r.number(kv.second, p + "." + key);
    }
  });
  if (s.migration.migrants >= s.particles)
    r.fail(pl, "planner.migration.migrants", "expected fewer migrants than particles");
}

Mission read_mission(const YAML::Node& root, const Reader& r, const std::filesystem::path& base_dir) {
  r.expect_map(root, "",
               {"name", "frame", "area", "terrain", "start", "goal", "altitude_band_m", "obstacles", "vehicle",
                "weights", "planner", "task_samples_per_segment"});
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
    if (band[0] < 0 || band[1] <= band[0]) r.fail(n, p, "expected [z_min, z_max] with 0 <= z_min < z_max");
    m.band = {band[0], band[1]};
  });
  read_obstacles(c, root, m);
  read_vehicle(r, root, m);
  read_weights(r, root, m);
  read_planner(r, root, m);
  r.optional(root, "", "task_samples_per_segment", [&](const auto& n, const auto& p) {
    m.planner.task_samples_per_segment = static_cast<int>(r.integer(n, p, 1, 1000));
  });
  return m;
}

}  // namespace

void validate_mission(const Mission& m, const std::string& origin) {
  const auto fail = [&](const std::string& what) { throw MissionError(origin + ": " + what); };
  const auto& area = m.world.area;
  const double r_safe = m.vehicle.safety_radius_m;
  for (const auto& [key, p] : {std::pair{"start", m.start}, std::pair{"goal", m.goal}}) {
    std::ostringstream where;
    where << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
    if (!area.contains_xy(p.x(), p.y()) || p.z() > area.height_m)
      fail(std::string(key) + ": " + where.str() + " is outside the area [0, " + std::to_string(area.width_m) +
           "] x [0, " + std::to_string(area.depth_m) + "] x [0, " + std::to_string(area.height_m) + "]");
    for (const world::Cylinder& c : m.world.obstacles) {
      const double d = (p.head<2>() - c.center).norm();
      if (d < c.radius + r_safe && p.z() < c.top_z())
        fail(std::string(key) + ": " + where.str() + " is inside obstacle '" + c.id + "' (within " +
             std::to_string(c.radius + r_safe) + " m of its centre and under its top)");
    }
  }
}

Mission load_mission_text(const std::string& yaml_text, const std::string& origin) {
  const Reader reader(origin);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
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

Mission load_mission_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MissionError(path + ": cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  return load_mission_text(text.str(), path);
}

}  // namespace uavplan::mission
