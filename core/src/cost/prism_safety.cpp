#include "uavplan/cost/prism_safety.hpp"

#include <algorithm>
#include <limits>

namespace uavplan::cost {

PrismSafety::PrismSafety(const world::World& world, double safety_radius_m)
    : prisms_(world.prisms), safety_radius_(safety_radius_m) {
  index_ = world::PrismIndex(prisms_, safety_radius_);
  max_clip_z_ = -std::numeric_limits<double>::infinity();
  for (const auto& p : prisms_) max_clip_z_ = std::max(max_clip_z_, p.top_z() + safety_radius_ + p.buffer_m);
}

double PrismSafety::sum(const Vec3* p, std::size_t n) const {
  if (prisms_.empty()) return 0;
  thread_local std::vector<std::size_t> near;
  double total = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const Vec3 &a = p[j], &b = p[j + 1];
    if (std::min(a.z(), b.z()) >= max_clip_z_) continue;  // above every prism
    index_.near(a.head<2>(), b.head<2>(), 0, near);
    for (std::size_t k : near)
      total += prisms_[k].severity * world::segment_prism_cost(prisms_[k], a, b, safety_radius_);
  }
  return total;
}

}  // namespace uavplan::cost
