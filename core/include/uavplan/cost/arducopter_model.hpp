#pragma once
// The flight ArduCopter makes of a mission's vehicle file (cost-model.md
// 4f), in the mission's terms: the file's waypoints and speed commands are
// flown by the autopilot model in its own frame, and the flown track comes
// back in the mission's ENU frame with its time, energy and monitoring
// points, for every term and check that samples the path.
#include <optional>
#include <vector>

#include "uavplan/autopilot/arducopter_flight.hpp"
#include "uavplan/autopilot/autopilot_frame.hpp"
#include "uavplan/cost/momentum_power.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

/// The flown path of one path and its speeds.
struct FlownPath {
  Path track;                   ///< ENU, from leaving the start to rest at the goal, within 2 mm of the flight
  std::vector<double> track_t;  ///< seconds from leaving the start, per track point
  std::vector<std::size_t> track_segment;  ///< per track point: the path's segment j being flown
  std::vector<Vec3> monitoring;            ///< S points per segment of the path, along the flight, then the end
  std::vector<double> waypoint_times_s;    ///< per vertex of the path: its closest approach (start 0)
  std::vector<double> segment_peak_mps;    ///< per segment: the fastest the flight goes while flying it
  std::vector<double> power_t, power_w;    ///< the power drawn, sampled within [0, duration_s] (for plots)
  double duration_s = 0;                   ///< flight_time_s
  double energy_j = 0;                     ///< 4c's power integrated over the flight
  double length_m = 0;                     ///< of the track
  double max_airspeed_mps = 0;
  bool completed = true;      ///< came to rest at the goal
  bool tilt_limited = false;  ///< the tilt limit capped the controller somewhere
};

/// The ArduCopter parameters a mission's vehicle keys stand for.
autopilot::ArduCopterParams arducopter_params(const mission::Vehicle& vehicle);
/// The airframe the momentum model describes (mass, flat-plate drag, air).
autopilot::Airframe airframe(const mission::Vehicle& vehicle);

class ArduCopterModel {
 public:
  /// Throws std::invalid_argument where the momentum model would (an
  /// efficiency outside (0, 1]).
  explicit ArduCopterModel(const mission::Mission& mission);

  /// The horizontal ground speed the file commands on each segment of
  /// `path` (nullopt: unchanged), from the segments' speeds after 4c's
  /// climb and descent caps (`capped`, one per segment): what the vehicle
  /// file holds (io::speed_commands).
  /// `holds_s`: seconds hovered at each point (one per point, or empty); a
  /// hold > 0 stops the vehicle there (as a waypoint's hold does).
  [[nodiscard]] autopilot::WaypointMission waypoint_mission(const Path& path, const std::vector<double>& capped,
                                                            const std::vector<double>& holds_s = {}) const;

  /// Flies `path` at `capped` (one speed per segment, after the caps),
  /// hovering `holds_s` (one per point, or empty) where the file holds.
  [[nodiscard]] FlownPath fly(const Path& path, const std::vector<double>& capped, int samples_per_segment,
                              const std::vector<double>& holds_s = {}) const;

  [[nodiscard]] const autopilot::ArduCopterParams& params() const { return params_; }
  [[nodiscard]] const autopilot::Airframe& airframe_model() const { return airframe_; }

 private:
  autopilot::ArduCopterParams params_;
  autopilot::Airframe airframe_;
  MomentumPower power_;
  std::optional<geodesy::LocalFrame> frame_;
  autopilot::FrameMap map_;
  double home_ground_;  ///< the terrain's height (ENU z) under the start: the file's altitudes are above it
  Vec3 wind_;           ///< the air's ENU velocity
  Vec2 to_enu_scale_;   ///< metres of ENU per autopilot metre, east and north, about home
};

}  // namespace uavplan::cost
