#pragma once
// The planner's inner-loop view of ArduCopter's flight (cost-model.md 4f,
// docs/autopilot-model.md section 6): the navigation target in closed form
// (autopilot::TargetTimeline) instead of the stepped closed loop; its time,
// its energy from the tabulated cruise power along the target's velocity,
// and a polyline of the flown path with three points for each blended
// corner (where the blend begins, its middle, where it ends). The vehicle
// lags the target by centimetres; every reported figure and the gate use
// the full model (ArduCopterModel).
#include <memory>
#include <vector>

#include "uavplan/autopilot/waypoint_navigator.hpp"
#include "uavplan/cost/power_table.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

class ArduCopterObjective {
 public:
  ArduCopterObjective(const mission::Mission& mission, std::shared_ptr<const PowerTable> power);

  struct Flight {
    double time_s = 0;
    double energy_j = 0;
    double length_m = 0;  ///< of `track`
  };
  /// Flies p[0..n) at `speeds` (one per segment, after the caps); `track`
  /// receives the flown polyline (ENU).
  Flight fly(const Vec3* p, std::size_t n, const double* speeds, std::vector<Vec3>& track) const;

 private:
  autopilot::NavigationLimits limits_;
  std::shared_ptr<const PowerTable> power_;
  Vec3 home_ = Vec3::Zero();
  double home_ground_ = 0;
  Vec2 to_autopilot_ = Vec2::Ones();  ///< autopilot metres per ENU metre, east and north, near home
  Vec2 to_enu_ = Vec2::Ones();        ///< its inverse (the inner loop multiplies)
  Vec3 wind_ = Vec3::Zero();
  double hover_w_ = 0;  ///< the cruise power at rest over the ground
};

}  // namespace uavplan::cost
