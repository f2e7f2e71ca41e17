#include "uavplan/cost/arducopter_objective.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "uavplan/autopilot/arducopter_flight.hpp"
#include "uavplan/autopilot/autopilot_frame.hpp"
#include "uavplan/autopilot/target_timeline.hpp"
#include "uavplan/cost/arducopter_model.hpp"

namespace uavplan::cost {

namespace {

// Gauss-Legendre rules on [-1, 1]. Where two legs are under way the speed
// is the length of their velocities' sum, which dips through the corner:
// four points. A leg alone accelerates or decelerates along one direction,
// its speed smooth (jerk ramped as a raised cosine): three points, within
// 1e-4 of four on the energy; two on a piece of ramp shorter than
// kShortRampS (what is left of a ramp beside a blend), which changes no
// energy by more than 3e-6 more (docs/autopilot-model.md, section 8).
template <std::size_t N>
struct GaussLegendre {
  std::array<double, N> x, w;
};
constexpr GaussLegendre<4> kBlend = {{-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526},
                                     {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538}};
constexpr GaussLegendre<2> kShortRamp = {{-0.5773502691896257, 0.5773502691896257}, {1.0, 1.0}};
constexpr double kShortRampS = 1.0;
constexpr GaussLegendre<3> kRamp = {{-0.7745966692414834, 0.0, 0.7745966692414834}, {5.0 / 9, 8.0 / 9, 5.0 / 9}};

// Where `rule` samples [x0, x1], and the interval's half-width, by which
// its weights scale.
template <std::size_t N>
struct Nodes {
  std::array<double, N> t;
  double half;
};
template <std::size_t N>
Nodes<N> nodes_on(const GaussLegendre<N>& rule, double x0, double x1) {
  Nodes<N> n;
  n.half = 0.5 * (x1 - x0);
  const double mid = 0.5 * (x0 + x1);
  for (std::size_t i = 0; i < N; ++i) n.t[i] = mid + n.half * rule.x[i];
  return n;
}

// The integral of f over [x0, x1] by `rule`.
template <std::size_t N, class F>
double integrate(const GaussLegendre<N>& rule, double x0, double x1, F&& f) {
  const Nodes<N> n = nodes_on(rule, x0, x1);
  double sum = 0;
  for (std::size_t i = 0; i < N; ++i) sum += rule.w[i] * f(n.t[i]);
  return n.half * sum;
}

}  // namespace

ArduCopterObjective::ArduCopterObjective(const mission::Mission& mission, std::shared_ptr<const PowerTable> power)
    : power_(std::move(power)),
      home_(mission.start),
      home_ground_(mission.world.terrain.height_at(mission.start.x(), mission.start.y())),
      wind_(mission.wind.velocity()) {
  const autopilot::ArduCopterParams params = arducopter_params(mission.vehicle);
  limits_ = params.nav;
  limits_.snap = params.snap();
  // Near the field the autopilot's frame is the mission's ENU scaled per axis.
  const autopilot::FrameMap map(mission.geo, mission.start);
  const Vec3 o = map.to_autopilot(mission.start);
  to_autopilot_ = {(map.to_autopilot(mission.start + Vec3::UnitX()) - o).head<2>().norm(),
                   (map.to_autopilot(mission.start + Vec3::UnitY()) - o).head<2>().norm()};
  to_enu_ = to_autopilot_.cwiseInverse();
  hover_w_ = power_->cruise_power_w(Vec3::Zero());
}

ArduCopterObjective::Flight ArduCopterObjective::fly(const Vec3* p, std::size_t n, const double* speeds,
                                                     std::vector<Vec3>& track) const {
  Flight out;
  track.clear();
  if (n == 0) return out;
  track.push_back(p[0]);
  if (n < 2) return out;
  thread_local autopilot::WaypointMission wm;
  wm.points.resize(n);
  wm.speed_commands.assign(n - 1, std::nullopt);
  wm.holds_s.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = p[i] - home_;
    wm.points[i] = {d.x() * to_autopilot_.x(), d.y() * to_autopilot_.y(), p[i].z() - home_ground_};
  }
  double last = -1;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const Vec3 d = p[j + 1] - p[j];
    const double length = d.norm();
    if (!(length > 0)) continue;
    const double h = speeds[j] * d.head<2>().norm() / length;
    if (h > 0 && h != last) wm.speed_commands[j] = last = h;
  }
  thread_local autopilot::TargetTimeline timeline;
  timeline.reset(wm, limits_);
  const auto& legs = timeline.legs();
  out.time_s = timeline.end();

  auto to_enu = [&](const Vec3& a) {
    return Vec3(home_.x() + a.x() * to_enu_.x(), home_.y() + a.y() * to_enu_.y(), a.z() + home_ground_);
  };
  // A blended corner: where it begins, its middle, where it ends. It lasts
  // `tau`, leg k's last tau seconds and leg k+1's first, when no other leg
  // is under way (leg k-1 ends before leg k decelerates, leg k+2 starts
  // after leg k+1 accelerates).
  // Written in place: at most three points a corner.
  track.resize(3 * (n - 2) + 2);
  std::size_t points = 1;
  for (std::size_t k = 0; k + 1 < legs.size(); ++k) {
    const autopilot::TimedLeg &a = legs[k], &b = legs[k + 1];
    const double tau = a.end() - b.start;
    if (tau > 0) {
      const autopilot::TargetTimeline::BlendMidpoint& mid = timeline.blend_midpoint(k);
      track[points++] = to_enu(a.origin + a.unit * a.profile.decelerating_distance_at(tau));
      track[points++] = to_enu(a.origin + a.unit * mid.distance + b.unit * mid.next_distance);
      track[points++] = to_enu(b.origin + b.unit * b.profile.accelerating_distance_at(tau));
    } else {
      track[points++] = p[k + 1];
    }
  }
  track[points++] = p[n - 1];
  track.resize(points);
  for (std::size_t i = 0; i + 1 < track.size(); ++i) out.length_m += (track[i + 1] - track[i]).norm();

  // Energy: the cruise power along the target's velocity, Gauss-Legendre on
  // each piece of the timeline where the same legs are under way; where one
  // leg flies alone its direction is located once and its cruise, at one
  // speed, needs one evaluation.
  const PowerTable& table = *power_;
  auto ground = [&](const Vec3& v) { return Vec3(v.x() * to_enu_.x(), v.y() * to_enu_.y(), v.z()); };
  const double hover_w = hover_w_;
  auto power = [&](const Vec3& v) {
    const Vec3 g = ground(v);
    return g.squaredNorm() > 1e-18 ? table.cruise_power_w(g) : hover_w;
  };
  // One leg under way over [a, b].
  auto alone = [&](const autopilot::TimedLeg& leg, double a, double b) {
    const Vec3 g = ground(leg.unit);
    const Vec3 along = g / g.norm();
    const double scale = g.norm();
    // In still air the airspeed's parts are the speed's times fixed ones.
    const bool calm = table.wind().isZero();
    const double along_h = along.head<2>().norm(), along_z = along.z();
    auto cruise = [&](double s) {
      if (!(s > 1e-9)) return hover_w;
      return calm ? table.airspeed_power_w(s * along_h, s * along_z) : table.cruise_power_w(s * along);
    };
    // The cruise at one speed, the ramps either side by quadrature: every
    // node's speed first, then the powers (as blend() below).
    const double c0 = std::clamp(leg.start + leg.profile.accel_end(), a, b);
    const double c1 = std::clamp(leg.start + leg.profile.decel_start(), a, b);
    std::array<double, 2 * kRamp.x.size()> speed{}, weight{};
    std::size_t nodes = 0;
    for (const auto& [x0, x1] : {std::pair{a, c0}, std::pair{c1, b}}) {
      if (!(x1 > x0)) continue;
      auto add = [&](const auto& rule) {
        const auto at = nodes_on(rule, x0, x1);
        for (std::size_t i = 0; i < rule.x.size(); ++i, ++nodes) {
          speed[nodes] = leg.profile.speed_at(at.t[i] - leg.start) * scale;
          weight[nodes] = at.half * rule.w[i];
        }
      };
      x1 - x0 < kShortRampS ? add(kShortRamp) : add(kRamp);
    }
    double energy = 0;
    for (std::size_t i = 0; i < nodes; ++i) energy += weight[i] * cruise(speed[i]);
    if (c1 > c0) energy += (c1 - c0) * cruise(leg.profile.cruise_speed() * scale);
    return energy;
  };
  // A corner: the two legs' velocities add.
  // The speeds at every node first, then the powers: the reads are
  // independent of each other and the out-of-order core overlaps them.
  auto blend = [&](const autopilot::TimedLeg& l0, const autopilot::TimedLeg& l1, double a, double b) {
    const auto at = nodes_on(kBlend, a, b);
    std::array<double, kBlend.x.size()> s0, s1;
    for (std::size_t i = 0; i < s0.size(); ++i) {
      s0[i] = l0.profile.speed_at(at.t[i] - l0.start);
      s1[i] = l1.profile.speed_at(at.t[i] - l1.start);
    }
    double sum = 0;
    for (std::size_t i = 0; i < s0.size(); ++i) sum += kBlend.w[i] * power(l0.unit * s0[i] + l1.unit * s1[i]);
    return at.half * sum;
  };
  // The blend rule keeps at most two legs under way (leg k-1 ends before
  // leg k decelerates, leg k+1 starts no earlier): the pieces in order are
  // each leg alone, then the corner to the next, a blend or a hover while
  // the vehicle holds.
  // Exactly, leg k-1 ends no later than leg k+1 starts; they meet where leg
  // k has no cruise and both its blends start at their earliest, and there
  // rounding of the clocks can put them a few ulps the wrong way round (a
  // quarter of near-converged paths). A piece that short overlaps its
  // neighbour for a nanosecond at most: nothing an energy shows.
  constexpr double kOrderSlackS = 1e-9;
  bool two_at_most = true;
  for (std::size_t k = 1; k + 1 < legs.size(); ++k)
    two_at_most = two_at_most && legs[k - 1].end() <= legs[k + 1].start + kOrderSlackS &&
                  legs[k - 1].end() <= legs[k].end() + kOrderSlackS;
  if (two_at_most) {
    for (std::size_t k = 0; k < legs.size(); ++k) {
      const autopilot::TimedLeg& leg = legs[k];
      const double a = k > 0 ? std::max(leg.start, legs[k - 1].end()) : leg.start;
      const double b = k + 1 < legs.size() ? std::min(leg.end(), legs[k + 1].start) : leg.end();
      if (!leg.profile.empty() && b > a) out.energy_j += alone(leg, a, b);
      if (k + 1 == legs.size()) break;
      const autopilot::TimedLeg& next = legs[k + 1];
      if (next.start < leg.end()) out.energy_j += blend(leg, next, next.start, leg.end());
      if (next.start > leg.end()) out.energy_j += (next.start - leg.end()) * hover_w;
    }
    return out;
  }
  // Otherwise (not the timeline's rule: kept for safety) the pieces between
  // every start and end, in order.
  thread_local std::vector<double> events;
  events.clear();
  for (const auto& leg : legs) events.push_back(leg.start), events.push_back(leg.end());
  std::sort(events.begin(), events.end());
  for (std::size_t e = 0; e + 1 < events.size(); ++e) {
    const double a = events[e], b = events[e + 1];
    if (!(b > a)) continue;
    std::size_t active = 0, only = 0;
    for (std::size_t k = 0; k < legs.size(); ++k)
      if (legs[k].start < b && legs[k].end() > a && !legs[k].profile.empty()) ++active, only = k;
    if (active == 1) {
      out.energy_j += alone(legs[only], a, b);
      continue;
    }
    out.energy_j += integrate(kBlend, a, b, [&](double t) {
      Vec3 v = Vec3::Zero();
      for (const auto& leg : legs)
        if (leg.start < t && t < leg.end()) v += leg.unit * leg.profile.speed_at(t - leg.start);
      return power(v);
    });
  }
  return out;
}

}  // namespace uavplan::cost
