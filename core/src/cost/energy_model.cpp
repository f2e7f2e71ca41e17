#include "uavplan/cost/energy_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "uavplan/cost/power_table.hpp"

namespace uavplan::cost {

namespace {

mission::Vehicle vehicle_with(const mission::EnergyParams& energy, double cruise_speed_mps) {
  mission::Vehicle v;
  v.energy = energy;
  v.cruise_speed_mps = cruise_speed_mps;
  return v;
}

}  // namespace

EnergyModel::EnergyModel(const mission::Vehicle& vehicle, const mission::Wind& wind)
    : kind_(vehicle.energy.model),
      e_max_j_(vehicle.energy.e_max_j),
      reserve_(vehicle.energy.reserve),
      cruise_(vehicle.cruise_speed_mps) {
  if (kind_ == mission::EnergyModelKind::paper) {
    paper_.emplace(vehicle.energy, vehicle.cruise_speed_mps);
    return;
  }
  const Vec3 w = wind.velocity();
  momentum_.emplace(vehicle, w);
  range_ = vehicle.speed_range;
  const double max_speed = std::max(cruise_, range_ ? range_->max_mps : 0.0);
  table_ = PowerTable::shared(vehicle, w, max_speed);
}

EnergyModel::EnergyModel(const mission::EnergyParams& energy, double cruise_speed_mps)
    : EnergyModel(vehicle_with(energy, cruise_speed_mps)) {}

EnergyModel::~EnergyModel() = default;
EnergyModel::EnergyModel(const EnergyModel&) = default;

FlightProfile EnergyModel::fly(const Path& path, const std::vector<double>& speeds,
                               std::vector<FlightPhase>* phases) const {
  if (!speeds.empty() && speeds.size() + 1 != path.size())
    throw std::invalid_argument("expected one speed per segment: " + std::to_string(path.size() - 1) + ", got " +
                                std::to_string(speeds.size()));
  if (momentum_) return momentum_->fly(path, speeds, phases);
  if (!speeds.empty())
    throw std::invalid_argument("speeds are given with the paper energy model, which flies the cruise speed only");
  FlightProfile out;
  out.energy_j = paper_->energy_j(path);
  double length = 0;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    const double l = (path[j + 1] - path[j]).norm();
    length += l;
    out.speeds_mps.push_back(path[j + 1] == path[j] ? 0.0 : cruise_);
    out.leg_time_s.push_back(l / cruise_);
  }
  out.time_s = length / cruise_;
  out.max_airspeed_mps = 0;  // the paper model has no airspeed
  return out;
}

double EnergyModel::energy_j(const Vec3* p, std::size_t n) const {
  if (paper_) return paper_->energy_j(p, n);
  return momentum_->fly(p, n, nullptr).energy_j;
}

double EnergyModel::planned_speed(const Vec3& d) const {
  if (!range_) return cruise_;
  const double best = table_->best_speed(table_->locate(d));
  // The airspeed limit wins over v_min, as the climb and descent caps do.
  return std::min(momentum_->airspeed_limited_speed(d, kAirspeedMarginMps), best);
}

double EnergyModel::objective_speed(const Vec3& d) const {
  if (!momentum_) return cruise_;
  const double wanted =
      range_ ? std::min(momentum_->airspeed_limited_speed(d, kAirspeedMarginMps), table_->best_speed(table_->locate(d)))
             : cruise_;
  return momentum_->capped_speed(d, wanted);
}

double EnergyModel::objective_energy_j(const Vec3* p, const double* lengths, std::size_t n, double length) const {
  if (paper_) return paper_->energy_j(p, lengths, n, length);
  if (!std::isfinite(length)) return std::numeric_limits<double>::infinity();
  // The flight profile of MomentumFlight::fly, with the tabulated power; no
  // allocation for mission-sized paths.
  struct Leg {
    PowerTable::Direction where;
    double length, speed;
    Vec3 direction;
  };
  constexpr std::size_t kStack = 72;
  std::array<Leg, kStack> stack_legs;
  std::array<double, kStack + 1> stack_corner;
  std::vector<Leg> heap_legs;
  std::vector<double> heap_corner;
  Leg* legs = stack_legs.data();
  double* corner = stack_corner.data();
  if (n > kStack) {
    heap_legs.resize(n);
    heap_corner.resize(n + 1);
    legs = heap_legs.data();
    corner = heap_corner.data();
  }
  std::size_t m = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    if (lengths[j] == 0) continue;
    const Vec3 d = (p[j + 1] - p[j]) / lengths[j];
    legs[m].direction = d;
    legs[m].where = table_->locate(d);
    legs[m].length = lengths[j];
    const double wanted =
        range_ ? std::min(momentum_->airspeed_limited_speed(d, kAirspeedMarginMps), table_->best_speed(legs[m].where))
               : cruise_;
    legs[m].speed = momentum_->capped_speed(d, wanted);
    ++m;
  }
  if (m == 0) return 0;
  const double a = momentum_->accel_max();
  profile::corner_speeds(legs, m, a, corner);
  double energy = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const Leg& leg = legs[j];
    const double c0 = corner[j], c1 = corner[j + 1];
    const auto [peak, up, down, cruise] = profile::segment_phases(leg.length, leg.speed, c0, c1, a);
    energy += table_->ramp_energy_j(leg.where, c0, peak) + table_->ramp_energy_j(leg.where, peak, c1);
    if (cruise > 0) energy += table_->cruise_power_w(leg.where, peak) * cruise / peak;
  }
  return energy;
}

std::vector<std::pair<double, double>> EnergyModel::power_profile(const Path& path, const std::vector<double>& speeds,
                                                                  std::size_t max_points) const {
  if (paper_) return paper_->power_profile(path, max_points);
  std::vector<FlightPhase> phases;
  momentum_->fly(path, speeds, &phases);
  std::vector<std::pair<double, double>> out;
  // A ramp's power changes along it: a few points each; a cruise is flat.
  const std::size_t per_ramp = std::clamp<std::size_t>(max_points / std::max<std::size_t>(1, 2 * phases.size()), 2, 16);
  const auto& power = momentum_->power();
  const double a = momentum_->accel_max();
  for (const FlightPhase& ph : phases) {
    const std::size_t points = ph.accel == 0 ? 2 : per_ramp;
    for (std::size_t i = 0; i < points; ++i) {
      const double f = static_cast<double>(i) / static_cast<double>(points - 1);
      const double s = ph.speed_from + f * (ph.speed_to - ph.speed_from);
      out.emplace_back(ph.start_s + f * ph.duration_s, power.power_w(s * ph.direction, ph.accel * a * ph.direction));
    }
  }
  return out;
}

std::vector<std::pair<double, double>> EnergyModel::battery_profile(const Path& path, const std::vector<double>& speeds,
                                                                    std::size_t max_points) const {
  std::vector<std::pair<double, double>> out{{0.0, 0.0}};
  if (paper_) {
    // The paper's samples end at the goal: the energy of each prefix.
    double flown = 0;
    const std::size_t stride = std::max<std::size_t>(1, path.size() / std::max<std::size_t>(1, max_points));
    for (std::size_t j = 1; j < path.size(); ++j) {
      flown += (path[j] - path[j - 1]).norm();
      if (j % stride != 0 && j + 1 != path.size()) continue;
      out.emplace_back(flown / cruise_, paper_->energy_j(path.data(), j + 1));
    }
    return out;
  }
  std::vector<FlightPhase> phases;
  momentum_->fly(path, speeds, &phases);
  const std::size_t stride = std::max<std::size_t>(1, phases.size() / std::max<std::size_t>(1, max_points));
  double used = 0;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    used += phases[i].energy_j;
    if (i % stride == 0 || i + 1 == phases.size()) out.emplace_back(phases[i].start_s + phases[i].duration_s, used);
  }
  return out;
}

}  // namespace uavplan::cost
