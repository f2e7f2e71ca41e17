// The closed-form navigation target (autopilot::TargetTimeline, LegProfile)
// that the optimiser's objective flies: its fast paths against the plain
// computations they replace; and where the stepped flight gives up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "uavplan/autopilot/arducopter_flight.hpp"
#include "uavplan/autopilot/target_timeline.hpp"

using namespace uavplan;
using autopilot::LegProfile;
using autopilot::NavigationLimits;
using autopilot::TargetTimeline;

namespace {

NavigationLimits limits(double speed_xy, double jerk) {
  NavigationLimits l;
  l.speed_xy = speed_xy;
  l.jerk = jerk;
  l.snap = 2 * jerk / 0.15;  // a jerk ramp as ATC_INPUT_TC = 0.15 s makes it
  return l;
}

// Random missions with steep climbs and descents (the vertical limits bind
// at their corners) and short legs (the blend may never begin).
autopilot::WaypointMission random_mission(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> xy(-30, 30), z(1, 25), u(0, 1);
  autopilot::WaypointMission m;
  const int n = 3 + static_cast<int>(u(rng) * 10);
  m.points.emplace_back(0, 0, 2);
  for (int i = 1; i < n; ++i) {
    const Vec3 last = m.points.back();
    m.points.push_back(u(rng) < 0.2 ? last + Vec3(u(rng), u(rng), 0.5 * u(rng)) : Vec3(xy(rng), xy(rng), z(rng)));
  }
  m.speed_commands.assign(m.points.size() - 1, std::nullopt);
  for (auto& c : m.speed_commands)
    if (u(rng) < 0.3) c = 1 + 9 * u(rng);
  return m;
}

// The blend search as it was first written: every 0.05 s scan point tested,
// then bisection to ArduCopter's loop period.
std::vector<double> starts_by_full_scan(const TargetTimeline& t, const NavigationLimits& lim) {
  const auto& legs = t.legs();
  auto allowed = [&](std::size_t k, double elapsed) {
    const auto &a = legs[k], &b = legs[k + 1];
    const double half = 0.5 * (a.profile.duration() - elapsed);
    const auto sa = a.profile.at(elapsed + half), sb = b.profile.at(half);
    const Vec3 p = a.unit * sa.distance - a.unit * a.profile.length() + b.unit * sb.distance;
    const Vec3 v = a.unit * sa.speed + b.unit * sb.speed;
    const Vec3 acc = a.unit * sa.accel + b.unit * sb.accel;
    return p.norm() < lim.wp_radius && v.norm() < std::min(a.profile.limits().speed, b.profile.limits().speed) &&
           acc.head<2>().norm() < lim.accel_corner * (1 + 1e-5) && std::abs(acc.z()) < lim.accel_z * (1 + 1e-5);
  };
  auto blend_start = [&](std::size_t k) {
    const auto &a = legs[k], &b = legs[k + 1];
    const double duration = a.profile.duration();
    if (a.profile.empty() || b.profile.empty()) return duration;
    const double lo = std::max(a.profile.decel_start(), duration - b.profile.accel_end());
    if (lo >= duration) return duration;
    if (allowed(k, lo)) return lo;
    double failed = lo;
    for (double e = lo + 0.05;; e += 0.05) {
      const double at = std::min(e, duration);
      if (allowed(k, at)) {
        double passed = at;
        while (passed - failed > 0.0025) {
          const double mid = 0.5 * (failed + passed);
          (allowed(k, mid) ? passed : failed) = mid;
        }
        return passed;
      }
      failed = at;
      if (at >= duration) return duration;
    }
  };
  std::vector<double> starts(legs.size(), 0.0);
  for (std::size_t k = 0; k + 1 < legs.size(); ++k) starts[k + 1] = starts[k] + blend_start(k);
  return starts;
}

// A leg's limits drawn at random; the jerk's ramp 0.15 s or (random_ramp)
// anywhere in 0.05-0.35 s.
autopilot::LegLimits random_leg_limits(std::mt19937_64& rng, bool random_ramp) {
  std::uniform_real_distribution<double> u(0, 1);
  autopilot::LegLimits l;
  l.jerk = 0.5 + 4 * u(rng);
  l.snap = 2 * l.jerk / (random_ramp ? 0.05 + 0.3 * u(rng) : 0.15);
  l.accel = 0.5 + 3 * u(rng);
  l.speed = 0.5 + 12 * u(rng);
  return l;
}

// Trial `trial`'s leg: random limits and length, every third one slowed
// part way (the mirror broken).
LegProfile random_trial_leg(std::mt19937_64& rng, int trial) {
  std::uniform_real_distribution<double> u(0, 1);
  const autopilot::LegLimits l = random_leg_limits(rng, trial % 2 == 0);
  LegProfile p(0.2 + 80 * u(rng), l);
  if (trial % 3 == 0) p.change_speed(0.5 * l.speed, 0.3 * p.duration());
  return p;
}

}  // namespace

// The search skips scan points it can prove fail; it must find the same
// start as testing them all, to the bit.
TEST(AutopilotTimeline, BlendSearchSkipsOnlyPointsThatFail) {
  std::mt19937_64 rng(26);
  std::size_t blends = 0, late = 0;
  for (const NavigationLimits& lim : {limits(10, 1), limits(3, 1), limits(6, 5)})
    for (int trial = 0; trial < 300; ++trial) {
      const auto m = random_mission(rng);
      TargetTimeline t;
      t.reset(m, lim);
      const auto expected = starts_by_full_scan(t, lim);
      for (std::size_t k = 1; k < t.legs().size(); ++k) {
        ASSERT_EQ(t.legs()[k].start, expected[k]) << "trial " << trial << " leg " << k;
        const auto& prev = t.legs()[k - 1];
        ++blends;
        if (t.legs()[k].start > prev.start + std::max(prev.profile.decel_start(), 0.0) + 0.05) ++late;
      }
    }
  EXPECT_GT(late, blends / 10) << "the missions must make the search scan";
}

// The blend's midpoint the search measured is where the two legs are half
// way between the next leg's start and this one's end (the objective's
// middle corner point reads it instead of evaluating the legs again).
TEST(AutopilotTimeline, BlendMidpointIsTheLegsAtTheBlendsMiddle) {
  std::mt19937_64 rng(11);
  std::size_t blended = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto m = random_mission(rng);
    TargetTimeline t;
    t.reset(m, limits(6, 2));
    const auto& legs = t.legs();
    for (std::size_t k = 0; k + 1 < legs.size(); ++k) {
      const auto& mid = t.blend_midpoint(k);
      if (!(legs[k].end() > legs[k + 1].start)) {
        EXPECT_EQ(mid.distance, 0.0);
        continue;
      }
      ++blended;
      const double at = 0.5 * (legs[k + 1].start + legs[k].end());
      EXPECT_NEAR(mid.distance, legs[k].profile.distance_at(at - legs[k].start), 1e-9) << trial << " " << k;
      EXPECT_NEAR(mid.next_distance, legs[k + 1].profile.distance_at(at - legs[k + 1].start), 1e-9) << trial;
    }
  }
  EXPECT_GT(blended, 100u);
}

// Rebuilding in place leaves nothing of the mission before.
TEST(AutopilotTimeline, ResetEqualsAFreshTimeline) {
  std::mt19937_64 rng(7);
  TargetTimeline reused;
  for (int trial = 0; trial < 100; ++trial) {
    const auto m = random_mission(rng);
    reused.reset(m, limits(8, 1));
    const TargetTimeline fresh(m, limits(8, 1));
    ASSERT_EQ(reused.legs().size(), fresh.legs().size());
    for (double t = 0; t < fresh.end() + 1; t += 0.37) {
      const auto a = reused.at(t), b = fresh.at(t);
      ASSERT_EQ(a.position, b.position);
      ASSERT_EQ(a.velocity, b.velocity);
    }
  }
}

TEST(AutopilotLegProfile, SpeedAtDistanceAtAndEndDistanceAreAtsOwn) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const autopilot::LegLimits l = random_leg_limits(rng, false);
    const LegProfile p(0.2 + 80 * u(rng), l);
    const LegProfile q = p;  // its own search hint
    for (double t = -0.1; t < p.duration() + 0.5; t += 0.013) {
      ASSERT_EQ(p.speed_at(t), q.at(t).speed) << t;
      ASSERT_EQ(p.distance_at(t), q.at(t).distance) << t;
    }
    EXPECT_EQ(p.end_distance(), q.at(p.duration()).distance);
    EXPECT_EQ(p.end_distance(), q.at(p.duration() + 3).distance);
  }
  EXPECT_EQ(LegProfile().speed_at(1), 0);
  EXPECT_EQ(LegProfile().distance_at(1), 0);
  EXPECT_EQ(LegProfile().end_distance(), 0);
}

// A leg walks to the phase from the one it found last (the objective's
// quadrature reads up from a leg's start and back from its end): reads in
// any order give what a search from the start gives.
TEST(AutopilotLegProfile, ReadsInAnyOrderAreThoseOfAFreshSearch) {
  std::mt19937_64 rng(29);
  for (int trial = 0; trial < 100; ++trial) {
    const LegProfile p = random_trial_leg(rng, trial), unread = p;
    std::vector<double> times;
    for (double t = -0.1; t < p.duration() + 0.5; t += 0.017) times.push_back(t);
    std::shuffle(times.begin(), times.end(), rng);
    for (double t : times) {
      const LegProfile speed = unread, distance = unread, state = unread;
      ASSERT_EQ(p.speed_at(t), speed.speed_at(t)) << trial << " " << t;
      ASSERT_EQ(p.distance_at(t), distance.distance_at(t)) << trial << " " << t;
      if (t > p.accel_end()) continue;
      ASSERT_EQ(p.accelerating_at(t).speed, state.accelerating_at(t).speed) << trial << " " << t;
    }
  }
}

// From rest to rest the deceleration is the acceleration run backwards
// (build_from_rest() mirrors the block rather than appending it): speed,
// acceleration and distance to go at time T - t are those at t.
TEST(AutopilotLegProfile, DecelerationIsTheAccelerationRunBackwards) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const autopilot::LegLimits l = random_leg_limits(rng, true);
    const double length = 0.2 + 80 * u(rng);
    const LegProfile p(length, l);
    const double end = p.duration();
    EXPECT_NEAR(p.end_distance(), length, 1e-9 * length);
    for (double t = 0; t <= end; t += 0.011) {
      const auto a = p.at(t), b = p.at(end - t);
      ASSERT_NEAR(a.speed, b.speed, 1e-9) << trial << " " << t;
      ASSERT_NEAR(a.accel, -b.accel, 1e-9) << trial << " " << t;
      ASSERT_NEAR(a.distance, length - b.distance, 1e-9 * length) << trial << " " << t;
    }
  }
}

// The blend search and the track's corners read the legs through these:
// accelerating_at() is at() itself (a shorter search), decelerating_at()
// at() from the end by the mirror, also after a change of speed has broken
// the mirror (then it asks at()).
TEST(AutopilotLegProfile, AcceleratingAndDeceleratingAtAreAtFromEitherEnd) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    const LegProfile p = random_trial_leg(rng, trial);
    const LegProfile q = p;
    for (double t = 0; t <= p.accel_end(); t += 0.007) {
      const auto a = p.accelerating_at(t), b = q.at(t);
      ASSERT_EQ(a.speed, b.speed) << trial << " " << t;
      ASSERT_EQ(a.accel, b.accel) << trial << " " << t;
      ASSERT_EQ(a.distance, b.distance) << trial << " " << t;
      ASSERT_EQ(p.accelerating_distance_at(t), b.distance) << trial << " " << t;
      if (t > p.duration() - p.decel_start()) continue;  // beyond the deceleration
      const auto c = p.decelerating_at(t), d = q.at(p.duration() - t);
      ASSERT_NEAR(c.speed, d.speed, 1e-9) << trial << " " << t;
      ASSERT_NEAR(c.accel, d.accel, 1e-9) << trial << " " << t;
      ASSERT_NEAR(c.distance, d.distance, 1e-9 * p.length()) << trial << " " << t;
      ASSERT_EQ(p.decelerating_distance_at(t), c.distance) << trial << " " << t;
    }
    // The objective's cruise reads its speed without a phase search.
    if (p.decel_start() > p.accel_end()) {
      EXPECT_EQ(p.cruise_speed(), q.speed_at(0.5 * (p.accel_end() + p.decel_start()))) << trial;
    }
  }
}

// The blend search skips and infers probes from these bounds: no state of
// the leg exceeds them, and they are reached.
TEST(AutopilotLegProfile, PeakMagnitudesBoundEveryStateAndAreReached) {
  std::mt19937_64 rng(19);
  for (int trial = 0; trial < 200; ++trial) {
    const LegProfile p = random_trial_leg(rng, trial);
    double jerk = 0;
    const auto peak = p.peak_magnitudes(jerk);
    EXPECT_LE(jerk, p.limits().jerk * (1 + 1e-12));
    autopilot::LegState seen;
    for (double t = 0; t <= p.duration() + 0.1; t += 0.001) {
      const auto s = p.at(t);
      ASSERT_LE(std::abs(s.accel), peak.accel * (1 + 1e-12) + 1e-12) << trial << " " << t;
      ASSERT_LE(std::abs(s.speed), peak.speed * (1 + 1e-12) + 1e-12) << trial << " " << t;
      ASSERT_LE(s.distance, peak.distance * (1 + 1e-12) + 1e-12) << trial << " " << t;
      seen = {std::max(seen.accel, std::abs(s.accel)), std::max(seen.speed, s.speed),
              std::max(seen.distance, s.distance)};
    }
    EXPECT_NEAR(seen.accel, peak.accel, 1e-3 * peak.accel + 1e-9) << trial;
    EXPECT_NEAR(seen.speed, peak.speed, 1e-3 * peak.speed + 1e-9) << trial;
    EXPECT_NEAR(seen.distance, peak.distance, 1e-6 * peak.distance) << trial;
  }
}

// Into a gale it cannot fly against, the flight ends, not completed, soon
// after the vehicle stops getting on, not at FlyOptions::max_time_s (7200 s
// of flight simulated made a plan into 25 m/s take two minutes); a headwind
// it can fly against still arrives.
TEST(ArduCopterFlight, AGaleItCannotFlyAgainstEndsTheFlightSoon) {
  autopilot::WaypointMission mission;
  mission.points = {Vec3(0, 0, 2), Vec3(50, 0, 2)};
  const autopilot::ArduCopterParams params;
  const autopilot::Airframe airframe;
  const autopilot::FlownTrajectory gale = autopilot::fly(mission, params, airframe, Vec3(-25, 0, 0));
  EXPECT_FALSE(gale.completed);
  EXPECT_LT(gale.duration_s, 300);
  const autopilot::FlownTrajectory headwind = autopilot::fly(mission, params, airframe, Vec3(-6, 0, 0));
  EXPECT_TRUE(headwind.completed);
  EXPECT_GT(headwind.duration_s, autopilot::fly(mission, params, airframe, Vec3::Zero()).duration_s);
}
