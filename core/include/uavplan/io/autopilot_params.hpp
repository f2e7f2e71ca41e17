#pragma once
// The autopilot parameters a plan assumes (issue 26): ArduCopter's WPNAV_*
// and ANGLE_MAX as the mission's vehicle keys give them, in ArduPilot's
// units, written as Mission Planner's parameter file (mission.param: one
// NAME,VALUE a line) and read back from one for `evaluate --params`.
#include <string>
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::io {

struct AutopilotParameter {
  std::string name;  ///< ArduPilot's name
  double value = 0;  ///< in ArduPilot's unit
  std::string unit;  ///< ArduPilot's unit, e.g. "cm/s"
  std::string key;   ///< the mission key it comes from, e.g. "vehicle.cruise_speed_mps"
};

/// What the vehicle must be set to for the plan to fly as scored.
std::vector<AutopilotParameter> arducopter_parameters(const mission::Vehicle& vehicle);

/// Parameters the model takes at ArduCopter's defaults and no file sets
/// (the attitude and position controllers' tuning is the vehicle's own).
std::vector<AutopilotParameter> assumed_arducopter_parameters();

/// mission.param: a header naming the mission, then NAME,VALUE lines.
std::string to_mission_planner_params(const mission::Mission& mission);

/// Sets the vehicle keys of every parameter the model reads that `text`
/// gives (Mission Planner's NAME,VALUE lines or QGroundControl's tab-separated
/// .params rows; # comments). Other names are ignored and returned. Throws
/// std::invalid_argument naming `origin`, the line and the parameter for a
/// line it cannot read or a value outside the key's range.
std::vector<std::string> apply_arducopter_parameters(const std::string& text, const std::string& origin,
                                                     mission::Vehicle& vehicle);

/// The parameter the model reads that an ignored `name` is most likely a
/// misspelling of (within two edits: WPNAV_RADUIS is WPNAV_RADIUS), or "".
std::string misspelt_parameter(const std::string& name);

}  // namespace uavplan::io
