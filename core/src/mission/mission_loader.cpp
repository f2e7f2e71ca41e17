// The mission file: its YAML read section by section (yaml_reader.hpp and
// the *_reader.cpp beside it), then checked whole (mission_limits.cpp).
#include "uavplan/mission/mission_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "uavplan/mission/limits.hpp"
#include "yaml_reader.hpp"

namespace uavplan::mission {

namespace {

using namespace reading;

Mission read_mission(const YAML::Node& root, const Reader& r, const std::filesystem::path& base_dir) {
  r.expect_map(root, "",
               Reader::keys("", {"name", "frame", "area", "terrain", "start", "goal", "altitude_band_m", "obstacles",
                                 "obstacles_from", "vehicle", "wind", "weights", "planner", "visit", "no_fly",
                                 "no_fly_from", "sorties"}));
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
  m.round_trip = read_round_trip(r, root);
  m.goal = m.round_trip ? m.start : read_endpoint(c, root, "goal", m);
  r.optional(root, "", "altitude_band_m", [&](const YAML::Node& n, const std::string& p) {
    const auto band = r.numbers(n, p, 2);  // its range: check_mission's
    m.band = {band[0], band[1]};
  });
  read_obstacles(c, root, m);
  read_obstacle_files(c, root, m);
  read_vehicle(r, root, m);
  // After the vehicle: a zone's margin and a point beside a tree count from r_safe.
  read_no_fly(c, root, m);
  read_no_fly_files(c, root, m);
  m.world.settle_obstacles_on_terrain();
  read_visits(c, root, m);
  read_sorties(r, root, m);
  read_wind(r, root, m);
  read_weights(r, root, m);
  read_planner(r, root, m);
  r.read_numbers(root, "", m);
  return m;
}

// The deepest node of `root` on the key path ("planner.migration.migrants":
// planner.migration when migrants is not given, its default being refused).
YAML::Node deepest(const YAML::Node& root, const std::string& key) {
  YAML::Node node;
  node.reset(root);  // (assignment would write through)
  std::stringstream parts(key);
  for (std::string part; std::getline(parts, part, '.');) {
    // "points[2]": the key, then the item of its list (a visit point's line,
    // not the list's).
    const auto bracket = part.find('[');
    const std::string name = part.substr(0, bracket);
    if (!node.IsMap() || !node[name]) break;
    const YAML::Node child = node[name];
    node.reset(child);
    if (bracket == std::string::npos) continue;
    char* end = nullptr;
    const unsigned long index = std::strtoul(part.c_str() + bracket + 1, &end, 10);
    if (!node.IsSequence() || !end || *end != ']' || index >= node.size()) break;
    const YAML::Node item = node[index];
    node.reset(item);
  }
  return node;
}

}  // namespace

Mission load_mission_text(const std::string& yaml_text, const std::string& origin) {
  const reading::Reader reader(origin);
  YAML::Node root;
  try {
    reading::check_node_budget(yaml_text, origin);
    const auto documents = YAML::LoadAll(yaml_text);
    if (documents.size() != 1)
      throw MissionError(origin + ": expected exactly one YAML document, found " + std::to_string(documents.size()));
    root = documents.front();
  } catch (const YAML::Exception& e) {
    throw MissionError(origin + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  try {
    Mission m = read_mission(root, reader, std::filesystem::path(origin).parent_path());
    try {
      check_mission(m);
    } catch (const MissionError& e) {  // said at the line of the key it refuses
      throw e.located(reader.where(deepest(root, e.key())));
    }
    return m;
  } catch (const YAML::Exception& e) {  // a type yaml-cpp could not convert
    throw MissionError(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

Mission load_mission_file(const std::string& path) {
  return load_mission_text(read_regular_file(path, limits::kMaxMissionFileBytes), path);
}

}  // namespace uavplan::mission
