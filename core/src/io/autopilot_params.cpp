#include "uavplan/io/autopilot_params.hpp"

#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "uavplan/io/edit_distance.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/mission/parameters.hpp"

namespace uavplan::io {

namespace {

// One parameter the model reads: its name, unit and scale to the vehicle
// key's SI unit, and the key.
struct Mapping {
  const char* name;
  const char* unit;
  double to_si;     // SI value = ArduPilot value * to_si
  const char* key;  // the mission key: its range is the parameter table's
  std::function<double&(mission::Vehicle&)> field;
};

const std::vector<Mapping>& mappings() {
  static const std::vector<Mapping> all = {
      {"WPNAV_SPEED", "cm/s", 0.01, "vehicle.cruise_speed_mps",
       [](mission::Vehicle& v) -> double& { return v.cruise_speed_mps; }},
      {"WPNAV_SPEED_UP", "cm/s", 0.01, "vehicle.climb_max_mps",
       [](mission::Vehicle& v) -> double& { return v.climb_max_mps; }},
      {"WPNAV_SPEED_DN", "cm/s", 0.01, "vehicle.descent_max_mps",
       [](mission::Vehicle& v) -> double& { return v.descent_max_mps; }},
      {"WPNAV_ACCEL", "cm/s/s", 0.01, "vehicle.accel_max_mps2",
       [](mission::Vehicle& v) -> double& { return v.accel_max_mps2; }},
      {"WPNAV_ACCEL_C", "cm/s/s", 0.01, "vehicle.accel_corner_mps2",
       [](mission::Vehicle& v) -> double& { return v.accel_corner_mps2; }},
      {"WPNAV_ACCEL_Z", "cm/s/s", 0.01, "vehicle.accel_z_max_mps2",
       [](mission::Vehicle& v) -> double& { return v.accel_z_max_mps2; }},
      {"WPNAV_JERK", "m/s/s/s", 1.0, "vehicle.jerk_max_mps3",
       [](mission::Vehicle& v) -> double& { return v.jerk_max_mps3; }},
      {"WPNAV_RADIUS", "cm", 0.01, "vehicle.wp_radius_m", [](mission::Vehicle& v) -> double& { return v.wp_radius_m; }},
      {"ANGLE_MAX", "cdeg", 0.01, "vehicle.tilt_max_deg",
       [](mission::Vehicle& v) -> double& { return v.tilt_max_deg; }},
  };
  return all;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

}  // namespace

std::string misspelt_parameter(const std::string& name) {
  constexpr std::size_t kMaxEdits = 2;
  if (name.size() > 64) return {};
  std::string best;
  std::size_t best_distance = kMaxEdits + 1;
  for (const Mapping& m : mappings())
    if (const std::size_t d = edit_distance(name, m.name); d > 0 && d < best_distance) best = m.name, best_distance = d;
  return best;
}

std::vector<AutopilotParameter> arducopter_parameters(const mission::Vehicle& vehicle) {
  std::vector<AutopilotParameter> out;
  mission::Vehicle v = vehicle;
  for (const Mapping& m : mappings()) {
    double si = m.field(v);
    if (std::string(m.name) == "WPNAV_ACCEL_C") si = v.corner_accel_mps2();  // written as resolved, never 0
    // ArduPilot stores cm and cm/s as whole numbers in its files; keep the plan's value exactly.
    out.push_back({m.name, si / m.to_si, m.unit, m.key});
  }
  return out;
}

std::vector<AutopilotParameter> assumed_arducopter_parameters() {
  return {{"ATC_INPUT_TC", 0.15, "s", ""}, {"PSC_POSXY_P", 1.0, "", ""}, {"PSC_VELXY_P", 2.0, "", ""},
          {"PSC_VELXY_I", 1.0, "", ""},    {"PSC_VELXY_D", 0.5, "", ""}, {"PSC_VELXY_IMAX", 1000, "cm/s/s", ""},
          {"PSC_POSZ_P", 1.0, "", ""},     {"PSC_VELZ_P", 5.0, "", ""},  {"WP_YAW_BEHAVIOR", 2, "", ""}};
}

std::string to_mission_planner_params(const mission::Mission& mission) {
  std::ostringstream s;
  // The name is data: escaped, so no line of it can read as a parameter.
  s << "# ArduCopter parameters the plan of mission '" << printable(mission.name.substr(0, 200))
    << "' assumes (uavplan).\n"
    << "# Load in Mission Planner: Config > Full Parameter List > Load from file, then Write Params.\n"
    << "# ArduCopter 4.x names and units (WPNAV_*: cm, cm/s, cm/s/s; ANGLE_MAX: centidegrees).\n";
  for (const AutopilotParameter& p : arducopter_parameters(mission.vehicle))
    s << p.name << "," << number_text(p.value) << "\n";
  s << "# Assumed at ArduCopter's defaults and not set here (the vehicle's own tuning):";
  for (const AutopilotParameter& p : assumed_arducopter_parameters()) s << " " << p.name << "=" << number_text(p.value);
  s << "\n";
  return s.str();
}

std::vector<std::string> apply_arducopter_parameters(const std::string& text, const std::string& origin,
                                                     mission::Vehicle& vehicle) {
  std::vector<std::string> ignored;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a byte-order mark
    const std::string body = trim(line.substr(0, line.find('#')));
    if (body.empty()) continue;
    std::vector<std::string> fields;
    std::string field;
    for (char c : body) {
      if (c == ',' || c == '\t' || c == ' ') {
        if (!field.empty()) fields.push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    if (!field.empty()) fields.push_back(field);
    // Mission Planner: NAME,VALUE; QGroundControl: SYSID COMPID NAME VALUE TYPE.
    std::string name, value;
    if (fields.size() == 2) {
      name = fields[0];
      value = fields[1];
    } else if (fields.size() == 5) {
      name = fields[2];
      value = fields[3];
    } else {
      throw std::invalid_argument(origin + ":" + std::to_string(number) +
                                  ": expected NAME,VALUE (Mission Planner) or a QGroundControl .params row");
    }
    const Mapping* m = nullptr;
    for (const Mapping& candidate : mappings())
      if (name == candidate.name) m = &candidate;
    if (!m) {
      ignored.push_back(name);
      continue;
    }
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || !std::isfinite(x))
      throw std::invalid_argument(origin + ":" + std::to_string(number) + ": " + name + ": '" + value +
                                  "' is not a number");
    const double si = x * m->to_si;
    const mission::Parameter& key = mission::parameter(m->key);
    if (!key.accepts(si))
      throw std::invalid_argument(origin + ":" + std::to_string(number) + ": " + name + " " + value + " " + m->unit +
                                  " is outside the range of " + m->key + " (" + mission::expected_text(key) + ")");
    m->field(vehicle) = si;
  }
  return ignored;
}

}  // namespace uavplan::io
