#include "uavplan/io/path_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace uavplan::io {

namespace {

Path read_result_json(const std::string& file, const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file + ": not valid JSON: " + e.what());
  }
  if (!j.contains("waypoints_enu") || !j["waypoints_enu"].is_array())
    throw std::runtime_error(file + ": waypoints_enu: expected a list of [x, y, z]");
  Path path;
  for (std::size_t i = 0; i < j["waypoints_enu"].size(); ++i) {
    const auto& p = j["waypoints_enu"][i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      throw std::runtime_error(file + ": waypoints_enu[" + std::to_string(i) + "]: expected [x, y, z] numbers");
    path.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  return path;
}

Path read_csv(const std::string& file, const std::string& text) {
  Path path;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double x = 0, y = 0, z = 0;
    std::string extra;
    if (!(fields >> x >> y >> z) || (fields >> extra) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw std::runtime_error(file + ":" + std::to_string(number) + ": expected 'x,y,z' (three finite numbers)");
    path.emplace_back(x, y, z);
  }
  return path;
}

}  // namespace

Path read_path_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot be opened");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto first = text.find_first_not_of(" \t\r\n");
  Path path = first != std::string::npos && text[first] == '{' ? read_result_json(file, text) : read_csv(file, text);
  if (path.size() < 2) throw std::runtime_error(file + ": a path needs at least a start and a goal (2 points)");
  return path;
}

}  // namespace uavplan::io
