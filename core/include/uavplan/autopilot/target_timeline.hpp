#pragma once
// ArduCopter's navigation target for a whole mission in closed form, for
// the planner's inner loop: one jerk-limited profile per leg, each leg
// starting when the previous one lets its blend begin (the same rule as
// WaypointNavigator, solved rather than stepped through), the target the
// sum of the legs under way. It leaves out what the airframe adds (lag,
// overshoot, the target's clock slowing); fly() has all of it.
#include <array>
#include <vector>

#include "uavplan/autopilot/leg_profile.hpp"
#include "uavplan/autopilot/waypoint_navigator.hpp"

namespace uavplan::autopilot {

struct TimedLeg {
  LegProfile profile;
  Vec3 origin = Vec3::Zero();
  Vec3 unit = Vec3::Zero();
  double start = 0;  ///< when the leg starts, on the mission's clock
  [[nodiscard]] double end() const { return start + profile.duration(); }
};

class TargetTimeline {
 public:
  TargetTimeline() = default;
  /// Holds in the mission are not modelled here (a hold stops the vehicle:
  /// the leg after it starts from rest when the hold ends).
  TargetTimeline(const WaypointMission& mission, const NavigationLimits& limits);
  /// The same, in place: the planner's inner loop keeps one per thread.
  void reset(const WaypointMission& mission, const NavigationLimits& limits);

  [[nodiscard]] const std::vector<TimedLeg>& legs() const { return legs_; }
  /// When the target comes to rest at the goal.
  [[nodiscard]] double end() const { return legs_.empty() ? 0.0 : legs_.back().end(); }
  /// The target (position, velocity, acceleration) at time t.
  [[nodiscard]] NavigationTarget at(double t) const;
  /// Where legs k and k+1 are along their lengths at the middle of their
  /// blend, half way between legs[k+1].start and legs[k].end(): the blend
  /// search's passing check measured them there. Zeros when they do not
  /// blend.
  struct BlendMidpoint {
    double distance = 0;       ///< along leg k
    double next_distance = 0;  ///< along leg k+1
  };
  [[nodiscard]] const BlendMidpoint& blend_midpoint(std::size_t k) const { return midpoints_[k]; }

 private:
  // The leg k's elapsed time at which leg k+1 starts (its profile's
  // duration when the blend never begins).
  [[nodiscard]] double blend_start(std::size_t k) const;
  struct BlendCheck {
    bool allowed = false;
    BlendMidpoint midpoint;
    /// What each test measures (position, speed, horizontal acceleration:
    /// squared lengths; vertical acceleration: its size) and its limit.
    std::array<double, 4> measured{}, limit{};
    /// Each test's value less its limit: the test passes below 0. Only the
    /// search past a failing first check needs them (the square roots).
    [[nodiscard]] std::array<double, 4> excess() const;
  };
  /// What blend_check() tests against at corner k (measured as there).
  [[nodiscard]] std::array<double, 4> blend_limits(std::size_t k) const;
  [[nodiscard]] BlendCheck blend_check(std::size_t k, double elapsed, const std::array<double, 4>& limit) const;
  /// Bounds on how fast each excess changes with the elapsed time.
  [[nodiscard]] std::array<double, 4> blend_rates(std::size_t k) const;

  std::vector<TimedLeg> legs_;
  mutable std::vector<BlendMidpoint> midpoints_;  // written by blend_start()
  NavigationLimits limits_;
};

}  // namespace uavplan::autopilot
