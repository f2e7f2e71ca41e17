#pragma once
// The mission reader's YAML layer (private to core/src/mission): a node
// reader that names the key path and line of every error, the numbers of
// the parameter table read through it, and the node budget checked before
// yaml-cpp builds a tree.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "uavplan/io/printable.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/mission/parameters.hpp"

namespace uavplan::mission::reading {

// Reads one YAML document with the key path of every node, so that each
// error can say where it is and what was expected.
class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& what,
                         ErrorKind kind = ErrorKind::invalid_input) const {
    throw MissionError(kind, path.empty() ? "(top level)" : path, what).located(where(node));
  }

  // "mission.yaml:12": the file and the node's line.
  std::string where(const YAML::Node& node) const {
    return node && node.Mark().line >= 0 ? origin_ + ":" + std::to_string(node.Mark().line + 1) : origin_;
  }

  // A map whose keys must all be in `allowed`.
  void expect_map(const YAML::Node& node, const std::string& path, const std::vector<std::string>& allowed) const {
    if (!node.IsMap()) fail(node, path, "expected a mapping");
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) fail(kv.first, path, "expected plain keys");
      const auto key = kv.first.Scalar();
      // yaml-cpp keeps both and answers the first: a silent override.
      if (!seen.insert(key).second) fail(kv.first, join(path, key), "is given twice");
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        // `agl_m: 2,0` in a flow mapping is agl_m: 2 and a key "0".
        const bool digits = !key.empty() && key.find_first_not_of("0123456789") == std::string::npos;
        fail(kv.first, join(path, key),
             "unknown key, expected one of: " + list +
                 (digits ? " (a decimal comma? YAML reads '2,5' as 2 and a key '5': write 2.5)" : ""));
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

  // A number of the parameter table, in its range (or its word, e.g. auto).
  double value(const YAML::Node& node, const std::string& path, const Parameter& p) const {
    if (!p.word.empty() && node.IsScalar() && node.Scalar() == p.word) return p.word_value;
    const double v = number(node, path);
    if (!p.accepts(v)) fail(node, path, "expected " + expected_text(p) + ", got " + shown(node.Scalar()));
    return v;
  }

  // Every number of the table that the mapping at `path` holds, into its field.
  void read_numbers(const YAML::Node& map, const std::string& path, Mission& m) const {
    for (const Parameter& p : kParameters)
      if (p.field.valid() && p.parent() == path)
        optional(map, path, std::string(p.name()),
                 [&](const YAML::Node& n, const std::string& q) { p.field.set(m, value(n, q, p)); });
  }

  // A scalar as it may be echoed in a message: cut, and printable only.
  static std::string shown(const std::string& text) {
    const std::string out = io::printable(text.substr(0, 40));
    return text.size() > 40 ? out + "..." : out;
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
  void optional(const YAML::Node& map, const std::string& path, const std::string& key, Fn read) const {
    if (const YAML::Node child = map[key]; child) read(child, join(path, key));
  }

  YAML::Node required(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node child = map[key];
    if (!child) fail(map, join(path, key), "is required");
    return child;
  }

  const std::string& origin() const { return origin_; }

  // The keys of the mapping at `path`: the table's numbers there, and `others`.
  static std::vector<std::string> keys(const std::string& path, std::vector<std::string> others) {
    for (const Parameter& p : kParameters)
      if (p.field.valid() && p.parent() == path) others.emplace_back(p.name());
    return others;
  }

 private:
  std::string origin_;
};

/// What the section readers share: the frame and where relative file names start.
struct Context {
  const Reader& r;
  std::filesystem::path base_dir;
  Frame frame = Frame::enu;
  std::optional<geodesy::LocalFrame> geo;
  double ref_alt = 0;
  bool ref_alt_given = false;  ///< area.ref_alt_m is in the file (else a DEM may give it)
};

/// Refuses a text of more than limits::kMaxYamlNodes values before it is
/// built (MissionError naming the line).
void check_node_budget(const std::string& yaml_text, const std::string& origin);

// The section readers (area_reader.cpp, world_reader.cpp, vehicle_reader.cpp,
// planner_reader.cpp), in the order read_mission calls them.
void read_area(Context& c, const YAML::Node& root, Mission& m);
void read_terrain(Context& c, const YAML::Node& root, Mission& m);
/// Horizontal ENU position of a {lat, lon} or {x, y} mapping.
Vec2 read_position(const Context& c, const YAML::Node& node, const std::string& path);
Vec3 read_endpoint(const Context& c, const YAML::Node& root, const char* key, const Mission& m);
void read_obstacles(const Context& c, const YAML::Node& root, Mission& m);
/// obstacles_from; then a note (Mission::notes) naming the obstacles, listed
/// or read, that lie wholly outside the area.
void read_obstacle_files(const Context& c, const YAML::Node& root, Mission& m);
/// A polygon's corners under `key` ([lat, lon] or [x, y]), checked simple,
/// counter-clockwise.
geometry::Polygon read_footprint(const Context& c, const YAML::Node& node, const std::string& p, const char* key);
// The sections of several legs (legs_reader.cpp).
/// `goal: start`: true (a round trip); a goal mapping: false.
bool read_round_trip(const Reader& r, const YAML::Node& root);
void read_visits(const Context& c, const YAML::Node& root, Mission& m);
void read_no_fly(const Context& c, const YAML::Node& root, Mission& m);
void read_no_fly_files(const Context& c, const YAML::Node& root, Mission& m);
void read_sorties(const Reader& r, const YAML::Node& root, Mission& m);
/// The geodata sources under `root[key]` (one mapping, or a list of them),
/// each with the path its messages name ("key" or "key[i]"). Geodata needs
/// a place on Earth: without one, an error naming the key.
std::vector<std::pair<YAML::Node, std::string>> geodata_sources(const Context& c, const YAML::Node& root,
                                                                const std::string& key);
void read_vehicle(const Reader& r, const YAML::Node& root, Mission& m);
void read_wind(const Reader& r, const YAML::Node& root, Mission& m);
void read_weights(const Reader& r, const YAML::Node& root, Mission& m);
void read_planner(const Reader& r, const YAML::Node& root, Mission& m);

}  // namespace uavplan::mission::reading
