// The sections of a mission of several legs (mission-file.md, "Missions of
// several legs"): `visit`, `goal: start`, `no_fly` and `sorties`. What
// makes a point or a zone impossible (outside the area, inside a tree or a
// zone) is check_mission's, at every point alike.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

#include "uavplan/geodata/geodata.hpp"
#include "uavplan/mission/limits.hpp"
#include "yaml_reader.hpp"

namespace uavplan::mission::reading {

namespace {

// A point beside a tree: at r + r_safe + standoff from its axis, `side_deg`
// clockwise from north (east is 90), `agl_m` above the terrain there.
Vec2 beside_tree(const Reader& r, const YAML::Node& node, const std::string& p, const Mission& m) {
  const std::string id = r.text(node["tree"], p + ".tree");
  const world::Cylinder* tree = nullptr;
  for (const auto& c : m.world.obstacles)
    if (c.id == id) tree = &c;
  if (!tree) r.fail(node["tree"], p + ".tree", "no obstacle has the id '" + id.substr(0, 64) + "'");
  double side = 0, standoff = 1.0;
  r.optional(node, p, "side_deg", [&](const YAML::Node& n, const std::string& q) {
    side = r.value(n, q, parameter("visit.points[].side_deg"));
  });
  r.optional(node, p, "standoff_m", [&](const YAML::Node& n, const std::string& q) {
    standoff = r.value(n, q, parameter("visit.points[].standoff_m"));
  });
  const double reach = tree->radius + m.vehicle.safety_radius_m + standoff;
  const double a = side * std::numbers::pi / 180;
  return tree->center + reach * Vec2(std::sin(a), std::cos(a));
}

VisitPoint read_visit_point(const Context& c, const YAML::Node& node, const std::string& p, std::size_t i,
                            const Mission& m) {
  const Reader& r = c.r;
  const bool geodetic = c.frame == Frame::geodetic;
  r.expect_map(node, p,
               {"id", geodetic ? "lat" : "x", geodetic ? "lon" : "y", "tree", "side_deg", "standoff_m", "agl_m"});
  const bool by_tree = static_cast<bool>(node["tree"]);
  if (by_tree && (node["lat"] || node["lon"] || node["x"] || node["y"]))
    r.fail(node, p, "give a position or a tree to stand beside, not both");
  if (!by_tree && (node["side_deg"] || node["standoff_m"]))
    r.fail(node, p, "side_deg and standoff_m place a point beside a tree: give its tree");
  VisitPoint v;
  v.id = node["id"] ? r.text(node["id"], p + ".id") : "visit-" + std::to_string(i + 1);
  if (v.id.size() > limits::kMaxObstacleIdBytes) r.fail(node["id"], p + ".id", "expected at most 64 bytes");
  const Vec2 xy = by_tree ? beside_tree(r, node, p, m) : read_position(c, node, p);
  const double agl = r.value(r.required(node, p, "agl_m"), p + ".agl_m", parameter("visit.points[].agl_m"));
  v.position = {xy.x(), xy.y(), m.world.terrain.height_at(xy.x(), xy.y()) + agl};
  return v;
}

}  // namespace

bool read_round_trip(const Reader& r, const YAML::Node& root) {
  const YAML::Node goal = root["goal"];
  if (!goal || !goal.IsScalar()) return false;
  if (goal.Scalar() != "start") r.fail(goal, "goal", "expected a mapping, or the word start (a round trip)");
  return true;
}

void read_visits(const Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const YAML::Node visit = root["visit"];
  if (!visit) return;
  r.expect_map(visit, "visit", {"order", "points", "hold_s"});
  r.optional(visit, "visit", "order", [&](const YAML::Node& n, const std::string& p) {
    const std::string order = r.text(n, p);
    if (order != "given" && order != "best") r.fail(n, p, "expected given or best, got '" + order + "'");
    m.visits.order = order == "best" ? VisitOrder::best : VisitOrder::given;
  });
  r.optional(visit, "visit", "hold_s", [&](const YAML::Node& n, const std::string& p) {
    m.visits.hold_s = r.value(n, p, parameter("visit.hold_s"));
  });
  const YAML::Node points = r.required(visit, "visit", "points");
  if (!points.IsSequence() || points.size() == 0 || points.size() > limits::kMaxVisitPoints)
    r.fail(points, "visit.points", "expected a list of 1 to 200 points");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string p = "visit.points[" + std::to_string(i) + "]";
    VisitPoint v = read_visit_point(c, points[i], p, i, m);
    if (!ids.insert(v.id).second) r.fail(points[i], p + ".id", "'" + v.id + "' is used twice");
    m.visits.points.push_back(std::move(v));
  }
}

void read_no_fly(const Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const YAML::Node list = root["no_fly"];
  if (!list) return;
  if (!list.IsSequence() || list.size() > limits::kMaxNoFlyZones)
    r.fail(list, "no_fly", "expected a list of at most 1000 polygons");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node node = list[i];
    const std::string p = "no_fly[" + std::to_string(i) + "]";
    const char* key = c.frame == Frame::geodetic ? "corners" : "polygon_m";
    r.expect_map(node, p, {"id", key, "margin_m"});
    world::Prism zone;
    zone.id = node["id"] ? r.text(node["id"], p + ".id") : "no-fly-" + std::to_string(i + 1);
    zone.footprint = read_footprint(c, node, p, key);
    zone.height = limits::kMaxHeightM;  // no top: the zone holds at every height of the band
    zone.no_fly = true;
    double margin = 0;
    r.optional(node, p, "margin_m", [&](const YAML::Node& n, const std::string& q) {
      margin = r.value(n, q, parameter("no_fly[].margin_m"));
    });
    // The checks keep r_safe from every obstacle; a zone's margin beyond it.
    zone.buffer_m = std::max(0.0, margin - m.vehicle.safety_radius_m);
    m.world.prisms.push_back(std::move(zone));
  }
}

// no_fly_from: one {file, margin_m} or a list of them: zones drawn in a GIS
// (GeoJSON, KML, GeoPackage, a CSV with WKT), read through the same GDAL
// allow-list as obstacles_from's buildings. Polygons only: a point is a
// tree, and says so.
void read_no_fly_files(const Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const auto sources = geodata_sources(c, root, "no_fly_from");
  if (sources.empty()) return;
  std::set<std::string> ids;
  std::size_t zones = 0;
  for (const auto& o : m.world.obstacles) ids.insert(o.id);
  for (const auto& o : m.world.prisms) ids.insert(o.id), zones += o.no_fly ? 1 : 0;
  for (const auto& [node, path] : sources) {
    r.expect_map(node, path, {"file", "margin_m"});
    geodata::ObstacleSource source;
    std::filesystem::path file = r.text(r.required(node, path, "file"), path + ".file");
    if (file.is_relative()) file = c.base_dir / file;
    source.file = file.string();
    source.radius_m = 1.0;  // a point comes through as a tree, refused below by name
    source.height_m = 1.0;  // replaced: a zone has no top
    m.input_files.push_back(source.file);
    double margin = 0;
    r.optional(node, path, "margin_m", [&](const YAML::Node& n, const std::string& q) {
      margin = r.value(n, q, parameter("no_fly[].margin_m"));
    });
    geodata::Obstacles found;
    try {
      found = geodata::read_obstacles(source, *c.geo, limits::kMaxNoFlyZones - zones);
    } catch (const std::exception& e) {
      r.fail(node, path, e.what());
    }
    if (!found.cylinders.empty())
      r.fail(node, path + ".file",
             "'" + found.cylinders.front().id.substr(0, 64) +
                 "' is a point: no-fly zones are polygons (trees belong in obstacles_from)");
    for (auto& zone : found.prisms) {
      if (!ids.insert(zone.id).second) r.fail(node, path, "id '" + zone.id.substr(0, 64) + "' is used twice");
      zone.height = limits::kMaxHeightM;  // no top: the zone holds at every height of the band
      zone.no_fly = true;
      zone.buffer_m = std::max(0.0, margin - m.vehicle.safety_radius_m);  // as no_fly's: beyond r_safe
      m.world.prisms.push_back(std::move(zone));
      ++zones;
    }
  }
}

void read_sorties(const Reader& r, const YAML::Node& root, Mission& m) {
  r.optional(root, "", "sorties", [&](const YAML::Node& n, const std::string& p) {
    const std::string s = r.text(n, p);
    if (s != "auto" && s != "none") r.fail(n, p, "expected auto or none, got '" + s + "'");
    m.sorties = s == "auto" ? Sorties::automatic : Sorties::one;
  });
}

}  // namespace uavplan::mission::reading
