#pragma once
// The prisms' part of J_safe (docs/prisms.md): per segment of the path, the
// exact cost of world::segment_prism_cost against each prism it can reach,
// found through a world::PrismIndex. A term of the polyline, so that it
// applies to whatever polyline is scored (the waypoints or the dense flown
// trajectory).
#include <cstddef>
#include <vector>

#include "uavplan/geometry/vec.hpp"
#include "uavplan/world/world.hpp"

namespace uavplan::cost {

class PrismSafety {
 public:
  PrismSafety(const world::World& world, double safety_radius_m);

  /// sum_k s_k sum_j cost(j, k) over the segments of p[0..n), unweighted.
  [[nodiscard]] double sum(const Vec3* p, std::size_t n) const;
  [[nodiscard]] bool empty() const { return prisms_.empty(); }

 private:
  std::vector<world::Prism> prisms_;
  world::PrismIndex index_;
  double safety_radius_ = 0;
  double max_clip_z_ = 0;  // above it no segment touches any prism
};

}  // namespace uavplan::cost
