#include "uavplan/planning/landing_check.hpp"

#include <cmath>
#include <cstdio>
#include <tuple>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"

namespace uavplan::planning {

namespace {

// Why the path cannot be scored at all.
std::optional<std::string> unscorable(const Path& path) {
  if (path.size() < 2) return "the path has " + std::to_string(path.size()) + " point(s); a path needs two";
  if (path.size() > mission::limits::kMaxPathPoints)
    return "the path has " + std::to_string(path.size()) + " points, more than " +
           std::to_string(mission::limits::kMaxPathPoints);
  double length = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!path[i].allFinite() || path[i].cwiseAbs().maxCoeff() > mission::limits::kMaxCoordinateM)
      return "point " + std::to_string(i) + " is not a finite position in the area's frame";
    if (i > 0) length += (path[i] - path[i - 1]).norm();
  }
  // The flight checks sample every 0.25 m: a path longer than any flight
  // would keep this process busy for hours (issue 28).
  if (length > mission::limits::kMaxScoredPathM)
    return "the path is " + std::to_string(static_cast<long long>(length / 1000)) + " km long, more than " +
           std::to_string(static_cast<long long>(mission::limits::kMaxScoredPathM / 1000)) + " km";
  return std::nullopt;
}

// Why the speeds cannot be flown as sent (the cost model checks the values
// against the vehicle's limits).
std::optional<std::string> unflyable_speeds(const mission::Mission& m, const PlanResult& r) {
  if (r.speeds.empty()) return std::nullopt;
  if (m.vehicle.energy.model == mission::EnergyModelKind::paper)
    return "speeds were sent for the paper model, which has none";
  if (r.speeds.size() + 1 != r.path.size())
    return std::to_string(r.speeds.size()) + " speeds for " + std::to_string(r.path.size() - 1) + " segments";
  for (const double v : r.speeds)
    if (!std::isfinite(v) || v < 0) return "a speed is negative or not finite";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> misplaced_ends(const mission::Mission& m, const Path& path, double tolerance_m) {
  if (path.empty()) return "the path has no points";
  for (const auto& [what, want, got] :
       {std::tuple{"start", m.start, path.front()}, std::tuple{"goal", m.goal, path.back()}}) {
    const double gap = (got - want).norm();
    if (gap <= tolerance_m) continue;
    char text[64];
    std::snprintf(text, sizeof text, "%.3f m", gap);
    return std::string("the path ") + (what[0] == 's' ? "starts " : "ends ") + text + " from the mission's " + what +
           " " + mission::describe_position(m, want) + ", at " + mission::describe_position(m, got);
  }
  return std::nullopt;
}

LandingCheck recheck_landed(const mission::Mission& m, PlanResult& r) {
  LandingCheck check;
  check.claimed_flyable = r.cost.flyable;
  if (const auto why = unscorable(r.path)) {
    r.cost = cost::CostBreakdown{};  // nothing to fly: every flag false
    check.disagreement = *why;
    return check;
  }
  auto why = unflyable_speeds(m, r);
  if (why) r.speeds.clear();  // scored at the cruise speed, and not flyable
  const cost::CostModel cost(m, r.energy_ignored ? 0.0 : m.weights.energy);
  r.cost = cost.breakdown(r.path, r.speeds);
  if (!why) why = misplaced_ends(m, r.path, kLandedEndToleranceM);
  if (why) r.cost.flyable = false;
  check.flyable = r.cost.flyable;
  check.scored_as_sent = !why;
  if (why)
    check.disagreement = *why;
  else if (check.claimed_flyable && !check.flyable)
    check.disagreement = "it was sent as flyable, and is not against this mission";
  return check;
}

}  // namespace uavplan::planning
