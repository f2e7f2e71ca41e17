#include "uavplan/planning/speed_choice.hpp"

#include "uavplan/optim/golden_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavplan::planning {

namespace {

bool chooses_speeds(const cost::CostModel& cost) { return cost.energy_weight() != 0 && cost.energy().plans_speeds(); }

// Where each segment's speed may go: the speed range, the airspeed limit
// (which wins over v_min) and the climb and descent caps (past which a
// higher command changes nothing).
struct SpeedBounds {
  std::vector<double> lo, hi;
};

SpeedBounds speed_bounds(const cost::EnergyModel& energy, const Path& path, const mission::SpeedRange& range) {
  SpeedBounds b;
  const auto& flight = *energy.momentum();
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    const Vec3 delta = path[j + 1] - path[j];
    double lo = range.min_mps, hi = range.max_mps;
    if (delta != Vec3::Zero()) {
      const Vec3 d = delta.normalized();
      hi = std::min(
          {hi, flight.airspeed_limited_speed(d, cost::EnergyModel::kAirspeedMarginMps), flight.capped_speed(d, hi)});
      lo = std::min(lo, hi);
    }
    b.lo.push_back(lo);
    b.hi.push_back(hi);
  }
  return b;
}

constexpr double kSpeedTolerance = 1e-4;  // m/s

// A command above the speed a segment can reach changes nothing in the
// profile, so the search may leave one there; but an autopilot that
// accelerates harder than a_max would fly it. Each segment gets the
// lowest command that flies the same: the peak it reaches, where that
// keeps the energy.
std::vector<double> lowest_equal_speeds(const cost::EnergyModel& energy, const Path& path, const SpeedBounds& bounds,
                                        std::vector<double> speeds, double best) {
  std::vector<cost::FlightPhase> phases;
  (void)energy.fly(path, speeds, &phases);
  std::vector<double> peak(speeds.size(), 0.0);
  for (const auto& ph : phases) peak[ph.segment] = std::max({peak[ph.segment], ph.speed_from, ph.speed_to});
  for (std::size_t j = 0; j < speeds.size(); ++j) {
    const double lower = std::max(bounds.lo[j], peak[j]);
    if (!(lower < speeds[j])) continue;
    std::vector<double> trial = speeds;
    trial[j] = lower;
    if (energy.fly(path, trial).energy_j <= best * (1 + 1e-12)) speeds = std::move(trial);
  }
  return speeds;
}

}  // namespace

std::optional<SingleSpeed> best_single_speed(const cost::EnergyModel& energy, const Path& path) {
  if (!energy.momentum() || path.size() < 2) return std::nullopt;
  // The least limit over the segments: one speed must keep all of them.
  const auto& flight = *energy.momentum();
  double hi = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j + 1 < path.size(); ++j)
    if (path[j + 1] != path[j])
      hi = std::min(hi, flight.airspeed_limited_speed((path[j + 1] - path[j]).normalized(),
                                                      cost::EnergyModel::kAirspeedMarginMps));
  if (!std::isfinite(hi) || hi < 0.2) return std::nullopt;
  const auto joules = [&](double v) { return energy.fly(path, std::vector<double>(path.size() - 1, v)).energy_j; };
  double best = energy.cruise_speed() <= hi ? energy.cruise_speed() : hi, best_energy = joules(best);
  optim::golden_section(joules, 0.1, hi, kSpeedTolerance, best, best_energy);
  return SingleSpeed{best, best_energy};
}

std::optional<SingleSpeed> best_single_speed(const cost::CostModel& cost, const Path& path) {
  if (!cost.flies_arducopter()) return best_single_speed(cost.energy(), path);
  const auto trapezoid = best_single_speed(cost.energy(), path);  // for the bounds only
  if (!trapezoid || path.size() < 2) return std::nullopt;
  const auto& flight = *cost.energy().momentum();
  double hi = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j + 1 < path.size(); ++j)
    if (path[j + 1] != path[j])
      hi = std::min(hi, flight.airspeed_limited_speed((path[j + 1] - path[j]).normalized(),
                                                      cost::EnergyModel::kAirspeedMarginMps));
  // Each step flies the whole path: a coarser tolerance than the trapezoid's.
  constexpr double kFlownSpeedTolerance = 0.1;
  const auto joules = [&](double v) { return cost.flown(path, std::vector<double>(path.size() - 1, v))->energy_j; };
  double best = std::min(cost.energy().cruise_speed(), hi), best_energy = joules(best);
  optim::golden_section(joules, 0.5, hi, kFlownSpeedTolerance, best, best_energy);
  return SingleSpeed{best, best_energy};
}

std::vector<double> planned_speeds(const cost::CostModel& cost, const Path& path) {
  if (!chooses_speeds(cost)) return {};
  std::vector<double> speeds;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    const Vec3 delta = path[j + 1] - path[j];
    speeds.push_back(delta == Vec3::Zero() ? cost.energy().cruise_speed()
                                           : cost.energy().planned_speed(delta.normalized()));
  }
  return speeds;
}

std::vector<double> optimise_speeds(const cost::CostModel& cost, const Path& path, std::vector<double> speeds) {
  if (!chooses_speeds(cost) || path.size() < 2) return {};
  const auto& energy = cost.energy();
  if (speeds.size() + 1 != path.size()) speeds = planned_speeds(cost, path);
  const SpeedBounds bounds = speed_bounds(energy, path, *energy.speed_range());
  const std::size_t n = speeds.size();
  for (std::size_t j = 0; j < n; ++j) speeds[j] = std::clamp(speeds[j], bounds.lo[j], bounds.hi[j]);
  // On the flight the mission is scored on: ArduCopter's (in the
  // optimiser's closed form), else 4c's profile.
  const auto joules = [&](const std::vector<double>& v) {
    return cost.flies_arducopter() ? cost.objective_flight(path, v).energy_j : energy.fly(path, v).energy_j;
  };
  double best = joules(speeds);
  for (int sweep = 0; sweep < 8; ++sweep) {
    const double before = best;
    // One segment at a time.
    for (std::size_t j = 0; j < n; ++j) {
      if (path[j + 1] == path[j] || bounds.lo[j] >= bounds.hi[j]) continue;
      std::vector<double> trial = speeds;
      double x = speeds[j];
      optim::golden_section(
          [&](double v) {
            trial[j] = v;
            return joules(trial);
          },
          bounds.lo[j], bounds.hi[j], kSpeedTolerance, x, best);
      speeds[j] = x;
    }
    // Neighbours together: both shifted by t, within both bounds.
    for (std::size_t j = 0; j + 1 < n; ++j) {
      const double lo = std::max(bounds.lo[j] - speeds[j], bounds.lo[j + 1] - speeds[j + 1]);
      const double hi = std::min(bounds.hi[j] - speeds[j], bounds.hi[j + 1] - speeds[j + 1]);
      if (!(hi > lo)) continue;
      std::vector<double> trial = speeds;
      double t = 0;
      optim::golden_section(
          [&](double shift) {
            trial[j] = speeds[j] + shift;
            trial[j + 1] = speeds[j + 1] + shift;
            return joules(trial);
          },
          lo, hi, kSpeedTolerance, t, best);
      speeds[j] += t;
      speeds[j + 1] += t;
    }
    if (before - best <= 1e-9 * before) break;
  }
  // A speed over what its leg peaks at flies the same and promises more.
  if (cost.flies_arducopter()) return cost.reachable_speeds(path, std::move(speeds));
  return lowest_equal_speeds(energy, path, bounds, std::move(speeds), best);
}

}  // namespace uavplan::planning
