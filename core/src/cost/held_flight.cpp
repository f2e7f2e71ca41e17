#include "uavplan/cost/held_flight.hpp"

#include <algorithm>
#include <stdexcept>

namespace uavplan::cost {

namespace {

// ArduCopter stops at a waypoint with a hold > 0: a stop without one is a
// hold of a millisecond (a millijoule of hover).
constexpr double kStopHoldS = 1e-3;

// The flight ArduCopter makes of it (cost-model.md 4f), holding and stopping
// where the file says; a hold at the take-off point is hover before the
// flight starts.
CostBreakdown arducopter_with_stops(const mission::Mission& mission, const CostModel& cost, const Path& path,
                                    const std::vector<double>& speeds, const std::vector<bool>& stop,
                                    const std::vector<double>& hold_s) {
  CostBreakdown b = cost.breakdown(path, speeds, holds_with_stops(path, stop, hold_s));
  const double before = std::max(0.0, hold_s.front());
  b.flight_time_s += before;
  b.energy_J += before * hover_power_w(mission, cost.energy());
  cost.settle_verdict(b);
  return b;
}

}  // namespace

std::vector<double> holds_with_stops(const Path& path, const std::vector<bool>& stop,
                                     const std::vector<double>& hold_s) {
  std::vector<double> holds(path.size(), 0.0);
  for (std::size_t i = 1; i + 1 < path.size(); ++i) holds[i] = std::max(hold_s[i], stop[i] ? kStopHoldS : 0.0);
  if (path.size() >= 2) holds.back() = std::max(0.0, hold_s.back());
  return holds;
}

double hover_power_w(const mission::Mission& mission, const EnergyModel& energy) {
  if (const MomentumFlight* f = energy.momentum()) return f->cruise_power_w(Vec3::UnitX(), 0.0);
  return mission.vehicle.energy.p_hover_w;
}

CostBreakdown breakdown_with_stops(const mission::Mission& mission, const CostModel& cost, const Path& path,
                                   const std::vector<double>& speeds, const std::vector<bool>& stop,
                                   const std::vector<double>& hold_s) {
  if (stop.size() != path.size() || hold_s.size() != path.size() ||
      (!speeds.empty() && speeds.size() + 1 != path.size()))
    throw std::invalid_argument("breakdown_with_stops: one stop and hold per point, one speed per segment");
  const EnergyModel& energy = cost.energy();
  if (cost.flies_arducopter()) return arducopter_with_stops(mission, cost, path, speeds, stop, hold_s);
  CostBreakdown b = cost.breakdown(path, speeds);
  // The pieces between stops, each flown from rest to rest.
  double time = 0, joules = 0, max_airspeed = 0;
  bool within_limits = true;
  std::vector<double> flown_speeds, leg_times;
  std::size_t from = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!stop[i] && i + 1 < path.size()) continue;
    const Path piece(path.begin() + static_cast<std::ptrdiff_t>(from),
                     path.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    const std::vector<double> piece_speeds =
        speeds.empty() ? std::vector<double>{}
                       : std::vector<double>(speeds.begin() + static_cast<std::ptrdiff_t>(from),
                                             speeds.begin() + static_cast<std::ptrdiff_t>(i));
    const FlightProfile f = energy.fly(piece, piece_speeds);
    time += f.time_s;
    joules += f.energy_j;
    within_limits = within_limits && f.within_limits;
    max_airspeed = std::max(max_airspeed, f.max_airspeed_mps);
    flown_speeds.insert(flown_speeds.end(), f.speeds_mps.begin(), f.speeds_mps.end());
    leg_times.insert(leg_times.end(), f.leg_time_s.begin(), f.leg_time_s.end());
    from = i;
  }
  double held = 0;
  for (const double h : hold_s) held += std::max(0.0, h);
  time += held;
  joules += held * hover_power_w(mission, energy);
  b.energy_J = joules;
  b.flight_time_s = time;
  b.within_limits = within_limits;
  b.max_airspeed_mps = max_airspeed;
  cost.settle_verdict(b);
  if (flown_speeds.size() + 1 == path.size()) b.speeds_mps = flown_speeds;
  if (leg_times.size() + 1 == path.size()) b.leg_time_s = leg_times;
  return b;
}

}  // namespace uavplan::cost
