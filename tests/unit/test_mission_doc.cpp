// docs/mission-file.md against the loader: every key the loader accepts is
// in the doc's key table, and every key in the table is one the loader
// accepts. The loader is asked, not read: a probe key is put at each mapping
// of a complete mission and the loader's "unknown key, expected one of: ..."
// lists what that mapping takes; each of those is probed in turn. So a key
// added to the loader and the doc together passes, and one added to either
// alone fails here, by name.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/mission/parameters.hpp"

using namespace uavplan;

namespace {

constexpr const char* kProbe = "zz_probe";

// Complete missions, one per frame: every section present, all valid.
const char* kGeodetic = R"(
name: doc-probe
frame: geodetic
area: {corners: [[47.37, 8.54], [47.3705, 8.5408]], ref_alt_m: 400, height_m: 30}
terrain: {flat_m: 400}
start: {lat: 47.3701, lon: 8.5401, agl_m: 2}
goal: {lat: 47.3704, lon: 8.5407, agl_m: 2}
altitude_band_m: [0.5, 4]
obstacles:
  - {id: t1, lat: 47.3702, lon: 8.5404, radius_m: 1, height_m: 5, severity: 1}
vehicle:
  safety_radius_m: 0.5
  energy: {e_max_j: 277000}
weights: {range: 1}
planner: {particles: 10, iterations: 5, islands: 1, migration: {interval: 5}, params: {}}
task_samples_per_segment: 4
visit: {order: best, hold_s: 1, points: [{id: v1, tree: t1, side_deg: 90, standoff_m: 1, agl_m: 2}]}
no_fly: [{id: z1, corners: [[47.37, 8.5405], [47.37, 8.5406], [47.3701, 8.5406]], margin_m: 1}]
sorties: none
)";
const char* kEnu = R"(
name: doc-probe
frame: enu
area: {size_m: [40, 30], height_m: 20, origin: {lat: 47.37, lon: 8.54}, ref_alt_m: 0}
terrain: {flat_m: 0}
start: {x: 2, y: 2, agl_m: 2}
goal: {x: 38, y: 28, agl_m: 2}
obstacles:
  - {id: t1, x: 20, y: 15, radius_m: 1, height_m: 5}
vehicle: {energy: {e_max_j: 277000}}
planner: {particles: 10, iterations: 5, islands: 1, migration: {interval: 5}}
)";

std::string load_error(const YAML::Node& mission) {
  std::ostringstream text;
  text << mission;
  try {
    mission::load_mission_text(text.str(), "probe.yaml");
  } catch (const mission::MissionError& e) {
    return e.what();
  }
  return "";
}

// Sets the node at `path` ("vehicle.energy", "obstacles[].x") to `value`,
// making the mappings on the way (a list gets one item). (yaml-cpp's Node
// assignment writes through: walking uses reset(), which rebinds.)
void put(YAML::Node root, const std::string& path, const YAML::Node& value) {
  YAML::Node node;
  node.reset(root);
  std::vector<std::string> parts;
  std::stringstream in(path);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    std::string key = parts[i];
    const bool item = key.size() > 2 && key.compare(key.size() - 2, 2, "[]") == 0;
    if (item) key.resize(key.size() - 2);
    const bool last = i + 1 == parts.size();
    if (last && !item) {
      node[key] = value;
      return;
    }
    if (item) {
      if (!node[key].IsSequence() || node[key].size() == 0) {
        YAML::Node list(YAML::NodeType::Sequence);
        list.push_back(YAML::Node(YAML::NodeType::Map));
        node[key] = list;
      }
      if (last) {
        node[key][0] = value;
        return;
      }
      YAML::Node next;
      next.reset(node[key][0]);
      node.reset(next);
    } else {
      if (!node[key].IsMap()) node[key] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next;
      next.reset(node[key]);
      node.reset(next);
    }
  }
}

// The keys the mapping at `path` takes, from the loader's own error; empty
// when `path` is no mapping with a fixed set of keys (a leaf).
std::set<std::string> keys_at(const std::string& yaml, const std::string& path, bool as_list) {
  YAML::Node root = YAML::Load(yaml);
  YAML::Node probe(YAML::NodeType::Map);
  probe[kProbe] = 1;
  if (path.empty()) {
    root[kProbe] = 1;
  } else if (as_list) {
    YAML::Node list(YAML::NodeType::Sequence);
    list.push_back(probe);
    put(root, path.substr(0, path.size() - 2), list);
  } else {
    put(root, path, probe);
  }
  const std::string error = load_error(root);
  // "probe.yaml:3: area.zz_probe: unknown key, expected one of: a, b, c" (list items as [0]).
  // (No std::regex: GCC 12 warns inside it under the sanitizers.)
  const std::string marker = std::string(kProbe) + ": unknown key, expected one of: ";
  const auto at = error.find(marker);
  if (at == std::string::npos) return {};
  const std::string listed = error.substr(at + marker.size(), error.find_first_of(";\n", at) - at - marker.size());
  std::set<std::string> keys;
  std::stringstream list(listed);
  for (std::string key; std::getline(list, key, ',');) {
    key.erase(0, key.find_first_not_of(' '));
    key.erase(key.find_last_not_of(" )") + 1);
    keys.insert(key);
  }
  return keys;
}

void crawl(const std::string& yaml, const std::string& path, std::set<std::string>& found, int depth = 0) {
  ASSERT_LT(depth, 6) << path;
  auto keys = keys_at(yaml, path, false);
  std::string prefix = path;
  if (keys.empty() && !path.empty()) {  // a list of mappings?
    keys = keys_at(yaml, path + "[]", true);
    if (keys.empty()) return;
    prefix = path + "[]";
  }
  for (const auto& key : keys) {
    const std::string child = prefix.empty() ? key : prefix + "." + key;
    found.insert(child);
    crawl(yaml, child, found, depth + 1);
  }
}

// The key column of every table row in the doc: | `a.b[].c` | ...
std::set<std::string> documented_keys() {
  std::ifstream in(std::string(UAVPLAN_DOCS) + "/mission-file.md");
  EXPECT_TRUE(in) << "docs/mission-file.md is missing";
  std::set<std::string> keys;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const auto end = line.find('`', 3);
    if (end == std::string::npos || line.compare(end, 3, "` |") != 0) continue;
    const std::string key = line.substr(3, end - 3);
    if (key.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_.[]") != std::string::npos) continue;
    EXPECT_TRUE(keys.insert(key).second) << key << " is in the table twice";
  }
  return keys;
}

// The limits column (the fourth) of each key's row.
std::map<std::string, std::string> documented_limits() {
  std::ifstream in(std::string(UAVPLAN_DOCS) + "/mission-file.md");
  std::map<std::string, std::string> limits;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    if (cells.size() < 4) continue;
    const std::string key = cells[0].substr(2, cells[0].find('`', 2) - 2);
    limits[key] = cells[3];
  }
  return limits;
}

std::string join(const std::set<std::string>& s) {
  std::string out;
  for (const auto& k : s) out += "  " + k + "\n";
  return out;
}

}  // namespace

TEST(MissionFileDoc, TheProbeMissionsLoad) {
  EXPECT_EQ(load_error(YAML::Load(kGeodetic)), "");
  EXPECT_EQ(load_error(YAML::Load(kEnu)), "");
}

TEST(MissionFileDoc, EveryKeyTheLoaderAcceptsIsHereAndNoOther) {
  // (A mapping whose keys depend on another key, e.g. on an energy model,
  // gets a probe mission per choice here.)
  std::set<std::string> accepted;
  for (const char* mission : {kGeodetic, kEnu}) crawl(mission, "", accepted);
  // A sanity floor: the crawl reached the nested mappings and the lists.
  for (const char* k : {"area.corners", "area.origin.lat", "vehicle.energy.dt_s", "planner.migration.migrants",
                        "obstacles[].radius_m", "obstacles_from.file", "start.agl_m"})
    EXPECT_TRUE(accepted.count(k)) << "the crawl did not find " << k;
  const auto documented = documented_keys();
  std::set<std::string> undocumented, unknown;
  for (const auto& k : accepted)
    if (!documented.count(k)) undocumented.insert(k);
  for (const auto& k : documented)
    if (!accepted.count(k)) unknown.insert(k);
  EXPECT_TRUE(undocumented.empty()) << "accepted by the loader, missing from docs/mission-file.md:\n"
                                    << join(undocumented);
  EXPECT_TRUE(unknown.empty()) << "in docs/mission-file.md, not accepted by the loader:\n" << join(unknown);
}

// The limits column says what the parameter table (parameters.hpp) holds:
// a range changed in the code and not in the doc, or the other way round,
// fails here by key.
TEST(MissionFileDoc, EveryRangeIsTheParameterTables) {
  const auto limits = documented_limits();
  ASSERT_GT(limits.size(), 50u);
  for (const auto& p : mission::kParameters) {
    const std::string key(p.key);
    const auto row = limits.find(key);
    if (row == limits.end()) {
      ADD_FAILURE() << key << " is in the parameter table, not in docs/mission-file.md";
      continue;
    }
    EXPECT_NE(row->second.find(mission::range_text(p)), std::string::npos)
        << key << ": docs/mission-file.md says '" << row->second << "', the table " << mission::range_text(p);
  }
}

// The text keys (obstacles_from.columns, .decimal) too: their limits column
// is the text table's.
TEST(MissionFileDoc, EveryTextKeyIsTheTextTables) {
  const auto limits = documented_limits();
  for (const auto& p : mission::kTextParameters) {
    const std::string key(p.key);
    const auto row = limits.find(key);
    if (row == limits.end()) {
      ADD_FAILURE() << key << " is in the text parameter table, not in docs/mission-file.md";
      continue;
    }
    EXPECT_NE(row->second.find(std::string(p.limits)), std::string::npos)
        << key << ": docs/mission-file.md says '" << row->second << "', the table " << p.limits;
  }
}
