#pragma once
// A mission: the paper's Init_file (mission-file.md) once loaded and checked.
#include <map>
#include <optional>
#include <string>

#include "uavplan/geodesy/local_frame.hpp"
#include "uavplan/geometry/vec.hpp"
#include "uavplan/world/world.hpp"

namespace uavplan::mission {

struct AltitudeBand {
  double min_m = 0.5;
  double max_m = 4.0;
};

struct EnergyParams {
  double p_hover_w = 222;
  double alpha = 0.2;  ///< W s^2 / m^2
  double beta = 2.0;   ///< W s^4 / m^2
  double e_max_j = 277000;
  double dt_s = 0.2;
};

struct Vehicle {
  double safety_radius_m = 0.5;
  double cruise_speed_mps = 3.0;
  double warn_clearance_m = 1.0;  ///< clearance beyond r_safe under which a result warns
  double wp_radius_m = 2.0;       ///< the autopilot's waypoint acceptance radius (WPNAV_RADIUS)
  EnergyParams energy;
};

struct Weights {
  double range = 1;
  double safe = 10;
  double task = 10;
  double energy = 1000;
};

struct Migration {
  int interval = 10;
  int migrants = 2;
  int timeout_ms = 200;
};

struct PlannerSettings {
  std::string preset;            ///< planner.preset; empty: the product default (planning/presets.hpp)
  bool algorithm_given = false;  ///< the mission file names planner.algorithm
  std::string algorithm = "gepso";
  int waypoints = 10;  ///< N; 0 means `auto` (from the reference routes)
  int particles = 100;
  int iterations = 100;
  std::uint64_t seed = 1;
  int islands = 4;
  Migration migration;
  std::map<std::string, double> params;  ///< algorithm options by name
  double deadline_s = 10;
  int task_samples_per_segment = 4;
};

enum class Frame { geodetic, enu };

struct Mission {
  std::string name;
  Frame frame = Frame::enu;
  std::optional<geodesy::LocalFrame> geo;  ///< set for geodetic missions
  world::World world;
  Vec3 start;
  Vec3 goal;
  AltitudeBand band;
  Vehicle vehicle;
  Weights weights;
  PlannerSettings planner;
};

}  // namespace uavplan::mission
