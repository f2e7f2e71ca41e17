#pragma once
// The paper's sampled energy model (cost-model.md section 4, `model: paper`;
// paper Eqs. 6-8, Fig. 4): a constant cruise speed sampled every dt.
#include <cstdint>

#include "uavplan/geometry/vec.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cost {

class PaperEnergy {
 public:
  PaperEnergy(const mission::EnergyParams& params, double cruise_speed_mps);

  /// E_total in joules. Closed form: inside a segment consecutive samples
  /// share one velocity (|v| = V, a = 0), so only the samples that straddle
  /// a corner, and the last one, are computed one by one. O(N), not O(K).
  [[nodiscard]] double energy_j(const Vec3* path, std::size_t count) const;
  [[nodiscard]] double energy_j(const Path& path) const { return energy_j(path.data(), path.size()); }
  /// Same, with the segment lengths and their sum already known (the cost
  /// model computes them once per evaluation for the range term too).
  [[nodiscard]] double energy_j(const Vec3* path, const double* segment_lengths, std::size_t count,
                                double length) const;

  /// The spec's sample loop, literally; O(K). Kept as the reference the
  /// closed form is tested against.
  [[nodiscard]] double energy_j_sampled(const Path& path) const;

  /// Power P_k at each sample time k dt, k = 1..K (for plots): the terms of
  /// the sample loop whose sum times dt is energy_j_sampled(). With more than
  /// `max_points` samples, every stride-th sample, plus every sample whose
  /// power differs from cruise (the corners), so memory stays bounded and
  /// no spike is lost; with more than 100 max_points samples, the cruise power
  /// at each waypoint only (the loop itself would take too long).
  [[nodiscard]] std::vector<std::pair<double, double>> power_profile(const Path& path,
                                                                     std::size_t max_points = SIZE_MAX) const;

  [[nodiscard]] double e_max_j() const { return params_.e_max_j; }

 private:
  /// The spec's sample loop: calls visit(k, P_k) for k = 1..K.
  template <class Visit>
  void for_each_sample(const Path& path, Visit&& visit) const;

  mission::EnergyParams params_;
  double speed_;
};

}  // namespace uavplan::cost
