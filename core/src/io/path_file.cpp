#include "uavplan/io/path_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "uavplan/io/json_reader.hpp"
#include "uavplan/mission/limits.hpp"

namespace uavplan::io {

namespace {

PathWithSpeeds read_result_json(const std::string& file, const std::string& text) {
  const nlohmann::json j = parse_json(file, text);
  if (!j.is_object())
    throw std::runtime_error(file + ": expected a uavplan result.json (an object with waypoints_enu)");
  if (!j.contains("waypoints_enu") || !j["waypoints_enu"].is_array())
    throw std::runtime_error(file + ": waypoints_enu: expected a list of [x, y, z]");
  Path path;
  for (std::size_t i = 0; i < j["waypoints_enu"].size(); ++i) {
    const auto& p = j["waypoints_enu"][i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      throw std::runtime_error(file + ": waypoints_enu[" + std::to_string(i) + "]: expected [x, y, z] numbers");
    path.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  PathWithSpeeds out{std::move(path), {}, false};
  // A paper-model result lists the cruise speed for every segment: the paper
  // model flies no other, so only a momentum result's speeds are given ones.
  if (j.contains("speeds_mps") && string_member(j, "energy_model", "", file) == "momentum") {
    const auto& v = j["speeds_mps"];
    if (!v.is_array()) throw std::runtime_error(file + ": speeds_mps: expected a list of numbers");
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number())
        throw std::runtime_error(file + ": speeds_mps[" + std::to_string(i) + "]: expected a number");
      out.speeds.push_back(v[i].get<double>());
    }
    out.speeds_from_momentum_result = true;
  }
  return out;
}

// A spreadsheet's export starts with the column names: a first row that is
// exactly x,y,z or x,y,z,speed (any case, any spaces; speed_mps too) is a
// header. `fields` is the row with its commas made spaces.
bool is_header_row(const std::string& fields) {
  std::istringstream in(fields);
  std::vector<std::string> names;
  for (std::string name; names.size() < 5 && in >> name;) {
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    names.push_back(name);
  }
  const bool xyz = names.size() >= 3 && names[0] == "x" && names[1] == "y" && names[2] == "z";
  return xyz && (names.size() == 3 || (names.size() == 4 && (names[3] == "speed" || names[3] == "speed_mps")));
}

PathWithSpeeds read_csv(const std::string& file, const std::string& text) {
  PathWithSpeeds out;
  std::istringstream in(text);
  std::string line;
  int last_line = 0;
  bool last_had_speed = false, first_row = true;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    // A European spreadsheet's export separates by semicolons, its decimal
    // separator the comma: "12,5;30;2,5" is 12.5, 30, 2.5.
    if (line.find(';') != std::string::npos) {
      std::replace(line.begin(), line.end(), ',', '.');
      std::replace(line.begin(), line.end(), ';', ' ');
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    if (std::exchange(first_row, false) && is_header_row(line)) continue;
    std::istringstream fields(line);
    double x = 0, y = 0, z = 0, speed = 0;
    std::string extra;
    const std::string where = file + ":" + std::to_string(number);
    if (!(fields >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw std::runtime_error(where +
                               ": expected numbers x,y,z or x,y,z,speed, or x;y;z with decimal commas (a header "
                               "row may name them)");
    const bool has_speed = static_cast<bool>(fields >> speed);
    if (!has_speed && !fields.eof()) throw std::runtime_error(where + ": the speed (4th column) is not a number");
    if (fields >> extra) throw std::runtime_error(where + ": expected at most 4 columns, x,y,z,speed");
    if (has_speed && !(std::isfinite(speed) && speed >= 0))
      throw std::runtime_error(where + ": the speed must be a finite number of m/s, >= 0");
    out.path.emplace_back(x, y, z);
    if (has_speed) out.speeds.push_back(speed);
    last_had_speed = has_speed;
    last_line = number;
  }
  // Every row but the goal's has a speed, or none has.
  if (out.speeds.empty()) return out;
  if (last_had_speed)
    throw std::runtime_error(file + ":" + std::to_string(last_line) +
                             ": the goal's row has a speed; segment j's speed is on row j (none on the goal's row)");
  if (out.speeds.size() + 1 != out.path.size())
    throw std::runtime_error(file + ": " + std::to_string(out.speeds.size()) + " of " +
                             std::to_string(out.path.size() - 1) +
                             " segments have a speed: give one on every row but the goal's, or none");
  return out;
}

// Given speeds are positive and finite where the segment has a length.
void check_speeds(const std::string& file, const PathWithSpeeds& p) {
  if (p.speeds.empty()) return;
  if (p.speeds.size() + 1 != p.path.size())
    throw std::runtime_error(file + ": " + std::to_string(p.speeds.size()) + " speeds for " +
                             std::to_string(p.path.size() - 1) + " segments");
  for (std::size_t j = 0; j < p.speeds.size(); ++j)
    if (p.path[j + 1] != p.path[j] && !(p.speeds[j] > 0 && std::isfinite(p.speeds[j]) && p.speeds[j] <= 1e3))
      throw std::runtime_error(file + ": the speed of segment " + std::to_string(j) +
                               " must be positive and finite (m/s), got " + std::to_string(p.speeds[j]));
}

}  // namespace

PathWithSpeeds read_path_with_speeds(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot be opened");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_path_with_speeds(file, buffer.str());
}

PathWithSpeeds parse_path_with_speeds(const std::string& file, const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  PathWithSpeeds p =
      first != std::string::npos && text[first] == '{' ? read_result_json(file, text) : read_csv(file, text);
  if (p.path.size() < 2) throw std::runtime_error(file + ": a path needs at least a start and a goal (2 points)");
  if (p.path.size() > mission::limits::kMaxPathPoints)
    throw std::runtime_error(file + ": " + std::to_string(p.path.size()) + " points; at most " +
                             std::to_string(mission::limits::kMaxPathPoints));
  check_speeds(file, p);
  return p;
}

Path read_path_file(const std::string& file) { return read_path_with_speeds(file).path; }

}  // namespace uavplan::io
