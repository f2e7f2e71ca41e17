#pragma once
// Shared inputs of the benchmarks: the orchard mission and paths on it.
#include <random>

#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/path_problem.hpp"

namespace uavplan::bench {

/// The orchard as examples/orchard.yaml has it: the momentum energy model
/// (the default), 3 m/s.
inline const mission::Mission& orchard() {
  static const mission::Mission m = mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml");
  return m;
}

/// Energy model variants of the orchard, for benchmarks that compare them.
/// momentum*: ArduCopter's flight (the default autopilot); trapezoid*: 4c's profile.
enum class Energy { paper, momentum, momentum_speeds, momentum_wind, trapezoid, trapezoid_speeds };
inline const char* energy_name(Energy e) {
  switch (e) {
    case Energy::paper:
      return "paper";
    case Energy::momentum:
      return "momentum";
    case Energy::momentum_speeds:
      return "momentum_speed_range";
    case Energy::trapezoid:
      return "momentum_trapezoid";
    case Energy::trapezoid_speeds:
      return "momentum_trapezoid_speed_range";
    default:
      return "momentum_speed_range_wind6";
  }
}
inline mission::Mission orchard(Energy e) {
  mission::Mission m = orchard();
  if (e == Energy::paper) m.vehicle.energy.model = mission::EnergyModelKind::paper;
  if (e == Energy::momentum_speeds || e == Energy::momentum_wind || e == Energy::trapezoid_speeds)
    m.vehicle.speed_range = mission::SpeedRange{1, 15};
  if (e == Energy::trapezoid || e == Energy::trapezoid_speeds) m.vehicle.autopilot = mission::Autopilot::trapezoid;
  if (e == Energy::momentum_wind) m.wind = {6, 250};
  return m;
}

/// `count` decision vectors for N = 10: uniform in the box (what the swarm
/// sees early) or within 1 m of the straight line at 2 m (near-converged).
inline std::vector<std::vector<double>> decision_vectors(const planning::PathProblem& p, bool near_converged,
                                                         std::size_t count = 1024) {
  std::mt19937_64 rng(123);
  std::uniform_real_distribution<double> u(0, 1);
  const auto guess = p.initial_guess();
  std::vector<std::vector<double>> out(count, std::vector<double>(p.dimension()));
  for (auto& x : out)
    for (std::size_t d = 0; d < x.size(); ++d)
      x[d] = near_converged ? guess[d] + (u(rng) - 0.5) * 2.0 : p.lower()[d] + u(rng) * (p.upper()[d] - p.lower()[d]);
  return out;
}

}  // namespace uavplan::bench
