#pragma once
// The energy of flying a path, in the model the mission names: the physical
// momentum model with its flight profile (cost-model.md 4c-4e, the default)
// or the paper's sampled model (section 4, `model: paper`).
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "uavplan/cost/flight_profile.hpp"
#include "uavplan/cost/paper_energy.hpp"
#include "uavplan/geometry/vec.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

class PowerTable;

class EnergyModel {
 public:
  /// Throws std::invalid_argument for a momentum vehicle whose efficiency
  /// is outside (0, 1].
  explicit EnergyModel(const mission::Vehicle& vehicle, const mission::Wind& wind = {});
  /// A vehicle with every default but `energy` and the cruise speed.
  EnergyModel(const mission::EnergyParams& energy, double cruise_speed_mps);
  ~EnergyModel();
  EnergyModel(const EnergyModel&);
  EnergyModel& operator=(const EnergyModel&) = delete;

  [[nodiscard]] mission::EnergyModelKind kind() const { return kind_; }

  /// Energy, time, limits and the commanded speeds of flying `path` at
  /// `speeds` (one per segment; empty: the cruise speed). Speeds with the
  /// paper model: std::invalid_argument.
  [[nodiscard]] FlightProfile fly(const Path& path, const std::vector<double>& speeds = {},
                                  std::vector<FlightPhase>* phases = nullptr) const;
  /// E_total at the cruise speed.
  [[nodiscard]] double energy_j(const Vec3* path, std::size_t count) const;
  [[nodiscard]] double energy_j(const Path& path) const { return energy_j(path.data(), path.size()); }

  /// The optimiser's energy: the path flown at the speeds the planner would
  /// give it (cost-model.md 4e: the speed rule below, or the cruise speed),
  /// from the momentum model's tabulated power (within 1e-4 of the exact
  /// figure; every reported figure is exact). `lengths`: the segment lengths.
  [[nodiscard]] double objective_energy_j(const Vec3* path, const double* lengths, std::size_t count,
                                          double length) const;
  /// How far under airspeed_max the planner keeps every phase: a vehicle
  /// file's speeds are written to the centimetre per second, and a plan on
  /// the limit itself would cross it when read back.
  static constexpr double kAirspeedMarginMps = 0.05;
  /// The planner's speed for a segment along unit direction d: the speed
  /// of least energy per metre in cruise, within speed_range_mps and the
  /// airspeed limit less kAirspeedMarginMps (the cruise speed when the
  /// planner chooses none).
  [[nodiscard]] double planned_speed(const Vec3& d) const;
  /// Whether the planner chooses speeds (a momentum vehicle with a speed range).
  [[nodiscard]] bool plans_speeds() const { return range_.has_value(); }
  [[nodiscard]] const std::optional<mission::SpeedRange>& speed_range() const { return range_; }

  /// Power over time, for plots: (t, P) pairs, at most about `max_points`.
  [[nodiscard]] std::vector<std::pair<double, double>> power_profile(const Path& path,
                                                                     const std::vector<double>& speeds = {},
                                                                     std::size_t max_points = 4000) const;
  /// Energy used by each time, for plots: (t, E so far) at every phase's
  /// end (momentum) or every waypoint (paper), at most about `max_points`.
  [[nodiscard]] std::vector<std::pair<double, double>> battery_profile(const Path& path,
                                                                       const std::vector<double>& speeds = {},
                                                                       std::size_t max_points = 4000) const;

  [[nodiscard]] double e_max_j() const { return e_max_j_; }
  [[nodiscard]] double reserve() const { return reserve_; }
  [[nodiscard]] double cruise_speed() const { return cruise_; }
  [[nodiscard]] const PaperEnergy* paper() const { return paper_ ? &*paper_ : nullptr; }
  [[nodiscard]] const MomentumFlight* momentum() const { return momentum_ ? &*momentum_ : nullptr; }
  /// The momentum model's tabulated power (null for the paper model).
  [[nodiscard]] const std::shared_ptr<const PowerTable>& power_table() const { return table_; }
  /// The speed of the segment along unit direction d, as the optimiser flies it: planned_speed() after the caps.
  [[nodiscard]] double objective_speed(const Vec3& d) const;

 private:
  mission::EnergyModelKind kind_;
  double e_max_j_, reserve_, cruise_;
  std::optional<mission::SpeedRange> range_;
  std::optional<PaperEnergy> paper_;
  std::optional<MomentumFlight> momentum_;
  std::shared_ptr<const PowerTable> table_;  // the momentum model's fast power, shared between copies
};

}  // namespace uavplan::cost
