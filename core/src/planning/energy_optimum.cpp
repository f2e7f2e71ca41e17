#include "uavplan/planning/energy_optimum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/planning/speed_choice.hpp"

namespace uavplan::planning {

namespace {

constexpr double kMarginM = 1e-3;  // off the circles, so that the route is clear, not touching

// e(psi): energy per metre of level cruise at the best speed, tabulated
// over headings (whole degrees, interpolated).
class EnergyPerMetre {
 public:
  EnergyPerMetre(const mission::Mission& m) {
    const cost::MomentumFlight flight(m.vehicle, m.wind.velocity());
    const double lo = m.vehicle.speed_range ? m.vehicle.speed_range->min_mps : m.vehicle.cruise_speed_mps;
    const double range_hi = m.vehicle.speed_range ? m.vehicle.speed_range->max_mps : m.vehicle.cruise_speed_mps;
    for (int deg = 0; deg <= 360; ++deg) {
      const double a = deg * std::numbers::pi / 180;
      const Vec3 d(std::cos(a), std::sin(a), 0);
      const double hi = std::min(range_hi, flight.airspeed_limited_speed(d, cost::EnergyModel::kAirspeedMarginMps));
      double best = std::numeric_limits<double>::infinity();
      if (hi > 0)  // a fine scan, then a local refinement: e(V) is smooth
        for (int i = 0; i <= 400; ++i) {
          const double v = std::min(hi, lo + (hi - lo) * i / 400.0);
          if (v > 0) best = std::min(best, flight.cruise_power_w(d, v) / v);
        }
      table_.push_back(best);
    }
  }
  [[nodiscard]] double at(const Vec2& d) const {
    double deg = std::atan2(d.y(), d.x()) * 180 / std::numbers::pi;
    if (deg < 0) deg += 360;
    const auto i = std::min<std::size_t>(static_cast<std::size_t>(deg), 359);
    const double t = deg - static_cast<double>(i);
    return (1 - t) * table_[i] + t * table_[i + 1];
  }

 private:
  std::vector<double> table_;
};

struct Circle {
  Vec2 c;
  double r;
};

bool blocked(const std::vector<Circle>& circles, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  for (const Circle& k : circles) {
    const double t = len2 > 0 ? std::clamp((k.c - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    if ((a + t * d - k.c).squaredNorm() < k.r * k.r * (1 - 1e-12)) return true;
  }
  return false;
}

// The graph's shortest route under e(psi) for K points per circle.
std::optional<EnergyOptimumStep> solve(const mission::Mission& m, const EnergyPerMetre& e, int k) {
  const double r_safe = m.vehicle.safety_radius_m;
  const double flight_z = std::max(m.start.z(), m.goal.z());
  std::vector<Circle> circles;
  for (const auto& o : m.world.obstacles)
    if (o.top_z() + r_safe > std::min(m.start.z(), m.goal.z()))  // lower trees are flown over
      circles.push_back({o.center, o.radius + r_safe});
  const geometry::Polygon area = m.world.area.outline();
  std::vector<Vec2> nodes{m.start.head<2>(), m.goal.head<2>()};
  const double stretch = 1 / std::cos(std::numbers::pi / k);  // the polygon circumscribes the circle
  for (const Circle& c : circles)
    for (int i = 0; i < k; ++i) {
      const double a = 2 * std::numbers::pi * (i + 0.5) / k;
      const Vec2 p = c.c + (c.r * stretch + kMarginM) * Vec2(std::cos(a), std::sin(a));
      bool free = geometry::contains(area, p);
      for (const Circle& o : circles) free = free && (p - o.c).norm() >= o.r;
      if (free) nodes.push_back(p);
    }
  const std::size_t n = nodes.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> prev(n, n);
  std::vector<bool> done(n, false);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  dist[0] = 0;
  queue.push({0, 0});
  while (!queue.empty()) {
    const auto [du, u] = queue.top();
    queue.pop();
    if (done[u]) continue;
    done[u] = true;
    if (u == 1) break;
    for (std::size_t v = 1; v < n; ++v) {  // edges found as they are needed: visibility is the cost
      if (done[v]) continue;
      const Vec2 d = nodes[v] - nodes[u];
      const double length = d.norm();
      if (length == 0) continue;
      const double w = length * e.at(d / length);
      if (!(du + w < dist[v])) continue;
      if (blocked(circles, nodes[u], nodes[v]) || !geometry::segment_inside(area, nodes[u], nodes[v])) continue;
      dist[v] = du + w;
      prev[v] = u;
      queue.push({dist[v], v});
    }
  }
  if (!std::isfinite(dist[1])) return std::nullopt;
  std::vector<Vec2> route;
  for (std::size_t v = 1; v != n; v = prev[v]) route.push_back(nodes[v]);
  std::reverse(route.begin(), route.end());
  EnergyOptimumStep step;
  step.points_per_circle = k;
  step.cruise_energy_j = dist[1];
  for (const Vec2& p : route) step.path.emplace_back(p.x(), p.y(), flight_z);
  step.path.front() = m.start;
  step.path.back() = m.goal;
  const cost::CostModel cost(m);
  step.speeds = optimise_speeds(cost, step.path);
  const auto flown = cost.energy().fly(step.path, step.speeds);
  step.flown_energy_j = flown.energy_j;
  for (std::size_t j = 0; j + 1 < step.path.size(); ++j) step.length_m += (step.path[j + 1] - step.path[j]).norm();
  return step;
}

}  // namespace

const EnergyOptimumStep& EnergyOptimum::best() const {
  return *std::min_element(steps.begin(), steps.end(),
                           [](const auto& a, const auto& b) { return a.flown_energy_j < b.flown_energy_j; });
}

std::optional<EnergyOptimum> energy_optimum(const mission::Mission& m, int max_k, std::size_t max_nodes) {
  // (Its graph knows circles only: buildings, docs/prisms.md, are not in it.)
  if (m.vehicle.energy.model != mission::EnergyModelKind::momentum || !m.world.terrain.is_flat() ||
      !m.world.prisms.empty())
    return std::nullopt;
  const double agl_start = m.start.z() - m.world.terrain.flat_height(),
               agl_goal = m.goal.z() - m.world.terrain.flat_height();
  if (std::abs(agl_start - agl_goal) > 1e-9) return std::nullopt;
  const EnergyPerMetre e(m);
  EnergyOptimum out;
  for (int k = 8; k <= max_k && static_cast<std::size_t>(k) * m.world.obstacles.size() <= max_nodes; k *= 2) {
    auto step = solve(m, e, k);
    if (!step) return std::nullopt;
    out.steps.push_back(std::move(*step));
  }
  if (out.steps.empty()) return std::nullopt;
  return out;
}

}  // namespace uavplan::planning
