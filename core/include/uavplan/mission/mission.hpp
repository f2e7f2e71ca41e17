#pragma once
// A mission: the paper's Init_file (mission-file.md) once loaded and checked.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "uavplan/geodesy/local_frame.hpp"
#include "uavplan/geometry/vec.hpp"
#include "uavplan/world/world.hpp"

namespace uavplan::mission {

struct AltitudeBand {
  double min_m = 0.5;
  double max_m = 4.0;
};

/// Which power model turns a flight into joules (cost-model.md 4, 4c).
enum class EnergyModelKind { momentum, paper };

/// Momentum theory with the thrust vector (cost-model.md 4c); the defaults
/// are a 3DR Solo class quadcopter.
struct MomentumParams {
  double mass_kg = 1.5;
  int rotors = 4;
  double rotor_radius_m = 0.127;
  double drag_area_m2 = 0.043;       ///< S_FP, equivalent flat-plate area
  double profile_power_w = 66;       ///< P_0, shaft
  double tip_speed_mps = 60;         ///< U_tip
  double induced_factor = 1.15;      ///< kappa
  double hover_power_w = 222;        ///< sets eta when `efficiency` is not given
  std::optional<double> efficiency;  ///< eta
  double avionics_w = 0;             ///< P_av
  double air_density = 1.225;        ///< rho
};

struct EnergyParams {
  EnergyModelKind model = EnergyModelKind::momentum;
  double e_max_j = 277000;
  double reserve = 0.2;  ///< fraction of e_max_j left on landing (within_battery)
  // The paper's sampled model (section 4, `model: paper`).
  double p_hover_w = 222;
  double alpha = 0.2;  ///< W s^2 / m^2
  double beta = 2.0;   ///< W s^4 / m^2
  double dt_s = 0.2;
  MomentumParams momentum;
};

/// Uniform steady horizontal wind (cost-model.md 4d), meteorological: the
/// direction it blows from, degrees clockwise from north.
struct Wind {
  double speed_mps = 0;
  double from_deg = 0;
  /// The air's velocity in ENU.
  [[nodiscard]] Vec3 velocity() const;
};

/// [v_min, v_max]: the planner chooses each segment's speed in it (4e).
struct SpeedRange {
  double min_mps = 1;
  double max_mps = 15;
};

/// Whose flight the cost and every check are taken on (cost-model.md 4f):
/// the trajectory ArduCopter 4.x flies of the mission file, or 4c's
/// trapezoid profile along the polyline (kept for the vectors).
enum class Autopilot { arducopter, trapezoid };

struct Vehicle {
  double safety_radius_m = 0.5;
  double cruise_speed_mps = 3.0;
  std::optional<SpeedRange> speed_range;  ///< momentum only
  double accel_max_mps2 = 2.5;            ///< a_max, ArduPilot WPNAV_ACCEL
  double climb_max_mps = 2.5;             ///< WPNAV_SPEED_UP
  double descent_max_mps = 1.5;           ///< WPNAV_SPEED_DN
  double airspeed_max_mps = 15;           ///< within_limits
  double warn_clearance_m = 1.0;          ///< clearance beyond r_safe under which a result warns
  double wp_radius_m = 2.0;               ///< ArduCopter's WPNAV_RADIUS: how far a corner is cut
  double acceptance_radius_m = 0.0;       ///< PX4's NAV_ACC_RAD: waypoints inside it are merged (0: none)
  Autopilot autopilot = Autopilot::arducopter;
  double jerk_max_mps3 = 1.0;     ///< WPNAV_JERK
  double accel_corner_mps2 = 0;   ///< WPNAV_ACCEL_C; 0: twice accel_max_mps2, as ArduCopter reads it
  double accel_z_max_mps2 = 1.0;  ///< WPNAV_ACCEL_Z
  double tilt_max_deg = 30;       ///< ANGLE_MAX
  EnergyParams energy;
  /// WPNAV_ACCEL_C as ArduCopter resolves it.
  [[nodiscard]] double corner_accel_mps2() const {
    return accel_corner_mps2 > 0 ? accel_corner_mps2 : 2 * accel_max_mps2;
  }
};

/// The name of an energy model as the mission file and the results spell it.
const char* to_string(EnergyModelKind model);
const char* to_string(Autopilot autopilot);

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
  int waypoints = 0;  ///< N; 0 means `auto` (from the reference routes), the default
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

/// A point the mission passes between start and goal (mission-file.md,
/// "Missions of several legs"): ENU, z above the datum like start and goal.
struct VisitPoint {
  std::string id;
  Vec3 position = Vec3::Zero();
};

/// The order the visit points are flown in: as listed, or the one of least
/// total J (planning/tour_order.hpp).
enum class VisitOrder { given, best };

/// Whether a mission longer than one battery is split into flights from
/// the start and back to it (`sorties: auto`) or refused as one flight.
enum class Sorties { one, automatic };

const char* to_string(VisitOrder order);

struct Visits {
  VisitOrder order = VisitOrder::given;
  std::vector<VisitPoint> points;
  /// Seconds the vehicle holds at each point: a hold makes ArduCopter stop
  /// there (a pass-through waypoint is cut like any corner), so each leg is
  /// flown from rest to rest as it was planned.
  double hold_s = 1;
};

struct Mission {
  std::string name;
  Frame frame = Frame::enu;
  std::optional<geodesy::LocalFrame> geo;  ///< set for geodetic missions
  world::World world;
  Vec3 start;
  Vec3 goal;
  Visits visits;            ///< points between start and goal; none: a mission of one leg
  bool round_trip = false;  ///< `goal: start`: back to where it began (the goal is the start)
  Sorties sorties = Sorties::one;
  AltitudeBand band;
  Vehicle vehicle;
  Wind wind;
  Weights weights;
  PlannerSettings planner;
  /// The files the mission was read from besides its own (terrain grid or
  /// DEM, obstacles_from), as opened: outputs must never replace them.
  std::vector<std::string> input_files;
  /// What the loader took that the file did not say (area.ref_alt_m from
  /// the DEM), and what it doubts (obstacles wholly outside the area): said
  /// in the summary, the report and result.json's notes.
  std::vector<std::string> notes;
};

/// A position as the user wrote it: lat/lon and height above the terrain
/// for a geodetic mission, ENU x, y, z otherwise.
std::string describe_position(const Mission& m, const Vec3& p);

}  // namespace uavplan::mission
