#pragma once
// The one cost every part of the system evaluates paths with (cost-model.md).
#include <limits>
#include <memory>
#include <vector>

#include "uavplan/cost/arducopter_model.hpp"
#include "uavplan/cost/arducopter_objective.hpp"
#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/cost/energy_model.hpp"
#include "uavplan/cost/prism_safety.hpp"
#include "uavplan/geometry/bucketed_keys.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/world/clearance.hpp"

namespace uavplan::cost {

namespace detail {
/// Four obstacles, lane by lane, as the candidate test reads them: the
/// effective disk's x and y extent, its centre, R^2 and clip height.
struct alignas(32) ObstacleBlock {
  static constexpr std::size_t kLanes = 4;
  double x_lo[kLanes], x_hi[kLanes], y_lo[kLanes], y_hi[kLanes];
  double cx[kLanes], cy[kLanes], radius_eff_sq[kLanes], clip_z[kLanes];
};
}  // namespace detail

class CostModel {
 public:
  /// How much wider than r + r_safe the optimiser's ArduCopter objective
  /// keeps the trees, and how far inside the altitude band (up to a quarter
  /// of the band's width): it flies the navigation target, which the vehicle
  /// follows to within centimetres (SITL: 0.07-0.16 m p95 across track,
  /// 0.10 m vertically), and the three points a corner gets are within a
  /// few of the blend.
  static constexpr double kTrackingAllowanceM = 0.15;

  /// `energy_weight` overrides the mission's p_energy (0 = energy-ignored).
  explicit CostModel(const mission::Mission& mission);
  CostModel(const mission::Mission& mission, double energy_weight);

  // Each term on its own (weighted, as in the spec).
  [[nodiscard]] double length_m(const Vec3* p, std::size_t n) const;
  [[nodiscard]] double safety(const Vec3* p, std::size_t n) const;  ///< J_safe
  [[nodiscard]] double task(const Vec3* p, std::size_t n) const;    ///< J_task
  [[nodiscard]] double area(const Vec3* p, std::size_t n) const;    ///< J_area (0 for a rectangle)
  [[nodiscard]] double energy_j(const Vec3* p, std::size_t n) const { return energy_.energy_j(p, n); }

  /// J_total of the path flown at `speeds` (one per segment; nullptr: the
  /// cruise speed), exactly as cost-model.md defines it. Stops early at +inf.
  [[nodiscard]] double total(const Vec3* p, std::size_t n, const double* speeds = nullptr) const;
  [[nodiscard]] double total(const Path& path, const std::vector<double>& speeds = {}) const {
    return total(path.data(), path.size(), speeds.empty() ? nullptr : speeds.data());
  }
  /// The optimiser's objective: J_total of the path flown at the speeds the
  /// planner would give it (EnergyModel::planned_speed), with the momentum
  /// model's tabulated power. Stops early at +inf.
  [[nodiscard]] double objective(const Vec3* p, std::size_t n) const;

  /// Every result field: the cost terms, the exact clearance and the
  /// flight checks of section 7, for the path flown at `speeds` (empty:
  /// the cruise speed). Wrong count, or speeds with the paper model:
  /// std::invalid_argument. `holds_s` (one per point, or empty): seconds
  /// the vehicle hovers at each point, at rest; only ArduCopter's flight
  /// takes them (cost::breakdown_with_stops flies the others).
  [[nodiscard]] CostBreakdown breakdown(const Path& path, const std::vector<double>& speeds = {},
                                        const std::vector<double>& holds_s = {}) const;

  /// The flight ArduCopter makes of `path` at `speeds` (as breakdown()
  /// takes them); nullopt unless the vehicle's autopilot is arducopter.
  [[nodiscard]] std::optional<FlownPath> flown(const Path& path, const std::vector<double>& speeds = {},
                                               const std::vector<double>& holds_s = {}) const;
  /// ArduCopter's flight of `path` at `speeds` (one per segment, before the
  /// caps) in the closed form the optimiser uses: its time and energy.
  /// Only where flies_arducopter().
  [[nodiscard]] ArduCopterObjective::Flight objective_flight(const Path& path, const std::vector<double>& speeds) const;
  /// `speeds` (one per segment) no faster than ArduCopter's flight reaches
  /// on each leg: a command over what the leg's S-curve peaks at flies the
  /// same and says more than is flown. Unchanged unless flies_arducopter().
  [[nodiscard]] std::vector<double> reachable_speeds(const Path& path, std::vector<double> speeds) const;
  /// Whether the figures are of ArduCopter's flight (cost-model.md 4f).
  [[nodiscard]] bool flies_arducopter() const { return arducopter_ != nullptr; }

  /// Safety cost of one segment against the mission's obstacle k, unweighted (Eq. 12).
  [[nodiscard]] double segment_obstacle_cost(const Vec3& a, const Vec3& b, std::size_t k) const;

  [[nodiscard]] const world::ClearanceChecker& clearance() const { return clearance_; }
  [[nodiscard]] const EnergyModel& energy() const { return energy_; }
  [[nodiscard]] double energy_weight() const { return p_energy_; }

  /// The fields that follow from the others, set in this one place: J_energy
  /// and J_total from the terms and energy_J, the battery figures, and
  /// `flyable` from every check (cost-model.md section 7).
  void settle_verdict(CostBreakdown& b) const;

 private:
  struct ObstacleTable;
  static double segment_cost(const ObstacleTable& obstacles, const Vec3& a, const Vec3& b, std::size_t k);
  // Calls visit(q) for each monitoring point of section 3, in order.
  // J_range + J_task + J_safe + J_area, with the segment lengths (and their
  // sum) left in `lengths`; +inf at once when J_task is.
  [[nodiscard]] double geometric_terms(const Vec3* p, std::size_t n, double* lengths, double& length) const;
  template <class Visit>
  void for_each_monitoring_point(const Vec3* p, std::size_t n, Visit&& visit) const;
  [[nodiscard]] double task_at(const std::vector<Vec3>& points) const;
  [[nodiscard]] double area_at(const std::vector<Vec3>& points) const;
  [[nodiscard]] CostBreakdown flown_breakdown(const Path& path, const std::vector<double>& speeds,
                                              const std::vector<double>& holds_s) const;

  // Obstacles as structure-of-arrays sorted by centre x: a segment looks
  // only at the contiguous x-range it can reach.
  struct ObstacleTable {
    std::vector<double> cx, cy, radius_eff, clip_z, severity;
    std::vector<double> radius_eff_sq;
    double max_clip_z = -std::numeric_limits<double>::infinity();
    double max_radius_eff = 0;
    std::vector<std::size_t> position;  // mission obstacle k -> its place in this table
    // The same obstacles in table order, four to a block; the lanes past
    // the last obstacle have clip height -inf, so they never hit.
    std::vector<detail::ObstacleBlock> blocks;
    geometry::BucketedKeys x_index;  // over cx: a segment's x-range in O(1)
  };
  static ObstacleTable obstacle_table(const std::vector<world::Cylinder>& cylinders, double r_safe);
  [[nodiscard]] double safety(const ObstacleTable& obstacles, const Vec3* p, std::size_t n) const;

  world::Terrain terrain_;
  world::Area area_;
  mission::AltitudeBand band_;
  mission::Weights weights_;
  int samples_per_segment_;
  EnergyModel energy_;
  world::ClearanceChecker clearance_;
  ObstacleTable obstacles_;
  PrismSafety prisms_;  // the buildings' part of J_safe (prism_safety.hpp)
  double p_energy_;
  double takeoff_landing_j_ = 0;                       // J: TAKEOFF to the start and LAND from the goal (arducopter)
  std::shared_ptr<const ArduCopterModel> arducopter_;  // set for autopilot: arducopter (momentum model)
  std::shared_ptr<const ArduCopterObjective> arducopter_objective_;  // its closed-form target, for objective()
  std::shared_ptr<const ObstacleTable> objective_obstacles_;         // r_safe + kTrackingAllowanceM
  mission::AltitudeBand objective_band_;                             // the band less the allowance (where it fits)
  [[nodiscard]] double task(const mission::AltitudeBand& band, const Vec3* p, std::size_t n) const;
  [[nodiscard]] double arducopter_objective(const Vec3* p, std::size_t n) const;
};

}  // namespace uavplan::cost
