#include "uavplan/planning/flight_repair.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "uavplan/cost/flight_checks.hpp"
#include "uavplan/geometry/polygon.hpp"
#include "uavplan/planning/speed_choice.hpp"

namespace uavplan::planning {

namespace {

// How far segment a -> b goes below z_min (low) and above z_max (high),
// sampled like the flight checks, and where along it (0 at a, 1 at b).
struct BandExcess {
  double low = 0, high = 0;
  double low_at = 0, high_at = 0;
};

BandExcess band_excess(const mission::Mission& m, const Vec3& a, const Vec3& b) {
  const double length = (b - a).norm();
  const auto steps = static_cast<int>(std::min(1e5, std::ceil(length / cost::kFlightCheckSpacingM)));
  BandExcess e;
  for (int i = 0; i <= steps; ++i) {
    const double t = steps == 0 ? 0.0 : static_cast<double>(i) / steps;
    const Vec3 p = a + t * (b - a);
    const double h = p.z() - m.world.terrain.height_at(p.x(), p.y());
    if (m.band.min_m - h > e.low) e = {m.band.min_m - h, e.high, t, e.high_at};
    if (h - m.band.max_m > e.high) e = {e.low, h - m.band.max_m, e.low_at, t};
  }
  return e;
}

// One pass over the band: a segment that dips (or rises) out of it has its
// inner ends moved up (or down) so that its worst point comes back inside by
// 1 cm, the lever of a fixed start or goal allowed for. A segment that is
// out both ways (over a crest) gets a waypoint at its worst point, in the
// middle of the band, if that lies outside the acceptance radius of both
// ends; with `insert_only` every segment out of the band does (moving the
// ends of one segment moves its neighbours too, and on a steep ridge the
// passes can chase each other). Returns whether anything changed.
bool band_pass(const mission::Mission& m, Path& path, bool insert_only) {
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    const auto e = band_excess(m, path[j], path[j + 1]);
    if (e.low <= 0 && e.high <= 0) continue;
    const bool first_fixed = j == 0, last_fixed = j + 2 == path.size();
    const double at = e.low > 0 ? e.low_at : e.high_at;
    const double lever = first_fixed && last_fixed ? 0.0 : first_fixed ? at : last_fixed ? 1 - at : 1.0;
    if (insert_only || (e.low > 0 && e.high > 0) || lever < 0.25) {
      const Vec3 p = path[j] + at * (path[j + 1] - path[j]);
      const double accept = m.vehicle.acceptance_radius_m;
      if ((p - path[j]).norm() < accept || (path[j + 1] - p).norm() < accept) continue;
      const double ground = m.world.terrain.height_at(p.x(), p.y());
      path.insert(
          path.begin() + static_cast<std::ptrdiff_t>(j) + 1,
          Vec3(p.x(), p.y(), std::clamp(ground + 0.5 * (m.band.min_m + m.band.max_m), 0.0, m.world.area.height_m)));
      return true;
    }
    const double shift = (e.low > 0 ? e.low + 0.01 : -(e.high + 0.01)) / lever;
    for (std::size_t k : {j, j + 1})
      if (k > 0 && k + 1 < path.size()) path[k].z() = std::clamp(path[k].z() + shift, 0.0, m.world.area.height_m);
    return true;
  }
  return false;
}

// The track the checks are taken on (ArduCopter's flight of the path, or
// the path itself) and, for each of its points, the path segment flown.
struct CheckedTrack {
  Path track;
  std::vector<std::size_t> segment;
};
CheckedTrack as_track(const Path& path) {
  CheckedTrack t{path, {}};
  for (std::size_t i = 0; i < path.size(); ++i) t.segment.push_back(i);
  return t;
}
CheckedTrack checked_track(const cost::CostModel& cost, const Path& path) {
  if (auto flown = cost.flown(path, planned_speeds(cost, path)))
    return {std::move(flown->track), std::move(flown->track_segment)};
  return as_track(path);
}

// Whether the path's own straight segments keep out of every tree's
// safety radius and inside the field (not only the track ArduCopter flies
// of them).
bool segments_clear(const mission::Mission& m, const cost::CostModel& cost, const Path& path) {
  const auto near = cost.clearance().closest_approach(path);
  return (!near || !(near->clearance_m < 0)) && cost::check_flight(m, path).inside_area;
}

// Moves the inner ends of path segment j by `step` along `away`; one end
// (beside start or goal) by as much more as its lever is short. False when
// both ends are fixed.
bool push_segment(Path& path, std::size_t j, const Vec3& where, const Vec3& away, double overlap) {
  const bool first_fixed = j == 0, last_fixed = j + 2 >= path.size();
  if (first_fixed && last_fixed) return false;
  const double length = (path[j + 1] - path[j]).norm();
  const double at =
      length > 0 ? std::clamp((where - path[j]).dot(path[j + 1] - path[j]) / (length * length), 0.0, 1.0) : 0.5;
  const double lever = first_fixed ? at : last_fixed ? 1 - at : 1.0;
  const double step = (0.01 + overlap) / std::max(lever, 0.25);
  for (std::size_t k : {j, j + 1})
    if (k > 0 && k + 1 < path.size()) path[k] += step * away;  // start and goal stay
  return true;
}

// The part of the track flown on each path segment (its points, and the
// first of the next segment's, so that the pieces join).
std::vector<Path> track_by_segment(const CheckedTrack& t, std::size_t segments) {
  std::vector<Path> pieces(segments);
  if (segments == 0 || t.segment.empty()) return pieces;
  const auto flown_on = [&](std::size_t i) {
    return std::min(t.segment[std::min(i, t.segment.size() - 1)], segments - 1);
  };
  for (std::size_t i = 0; i < t.track.size(); ++i) {
    const std::size_t j = flown_on(i);
    pieces[j].push_back(t.track[i]);
    if (i > 0 && flown_on(i - 1) != j) pieces[flown_on(i - 1)].push_back(t.track[i]);  // where the next one starts
  }
  return pieces;
}

// Which way out of the obstacle a closest approach is pushed: away from
// the trunk, or from the nearest point of a building's footprint (out of
// it when the point is inside); up where it passes over the top.
Vec3 away_from(const mission::Mission& m, const world::ClosestApproach& near) {
  Vec3 away = Vec3::UnitZ();
  if (near.prism) {
    const auto& b = m.world.prisms[near.obstacle];
    const Vec2 at = near.where.head<2>();
    const Vec2 nearest = geometry::nearest_on_boundary(b.footprint, at);
    const Vec2 out = geometry::contains(b.footprint, at) ? Vec2(nearest - at) : Vec2(at - nearest);
    if (near.where.z() < b.top_z() && out.norm() > 1e-9) away = Vec3(out.x(), out.y(), 0).normalized();
  } else {
    const auto& tree = m.world.obstacles[near.obstacle];
    const Vec3 from(near.where.x() - tree.center.x(), near.where.y() - tree.center.y(), 0);
    if (near.where.z() < tree.top_z() && from.norm() >= 1e-9) away = from.normalized();
  }
  return away;
}

// Passes (16 at most) over the path: each segment whose piece of the track
// (ArduCopter's flight of the path; with `own_segments`, the segment
// itself) offends is moved by push(next, j, piece), which says whether it
// moved anything; every such segment in one pass (a long corridor has
// dozens).
template <class Push>
Path push_segments(const cost::CostModel& cost, Path path, bool own_segments, Push&& push) {
  for (int pass = 0; pass < 16; ++pass) {
    const CheckedTrack t = own_segments ? as_track(path) : checked_track(cost, path);
    const auto pieces = track_by_segment(t, path.size() - 1);
    Path next = path;
    bool pushed = false;
    for (std::size_t j = 0; j < pieces.size(); ++j)
      if (!pieces[j].empty()) pushed |= push(next, j, pieces[j]);
    if (!pushed) break;
    path = std::move(next);
  }
  return path;
}

// Pushes the inner ends of each segment whose flight enters a tree's (or a
// building's) safety radius out by the overlap plus 1 cm, away from it (or
// up, where it passes over the top). The swarm searches with the planning margin, so in
// a gap narrower than the margin it settles where the wider trees overlap
// least, which may be a few cm inside the real radius; and ArduCopter's
// blend cuts a corner inwards.
Path push_out_of_trees(const mission::Mission& m, const cost::CostModel& cost, Path path, bool own_segments = false) {
  return push_segments(cost, std::move(path), own_segments, [&](Path& next, std::size_t j, const Path& piece) {
    const auto near = cost.clearance().closest_approach(piece);
    if (!near || !(near->clearance_m < 0)) return false;
    return push_segment(next, j, near->where, away_from(m, *near), -near->clearance_m);
  });
}

// Where the flight leaves the field (at a reflex corner ArduCopter's blend
// cuts across the outside; along an edge a route hugs, by millimetres),
// moves the ends of each such segment inwards by the excess plus 1 cm.
Path push_into_area(const mission::Mission& m, const cost::CostModel& cost, Path path, bool own_segments = false) {
  const geometry::Polygon outline = m.world.area.outline();
  return push_segments(cost, std::move(path), own_segments, [&](Path& next, std::size_t j, const Path& piece) {
    // The flight checks' exact segment test: its worst point and how far out.
    const auto checks = cost::check_flight(m, piece);
    const auto v = std::find_if(checks.violations.begin(), checks.violations.end(),
                                [](const cost::FlightViolation& x) { return x.check == "inside_area"; });
    if (v == checks.violations.end()) return false;
    // Inwards: down the distance's gradient at the worst point.
    const Vec2 q = v->where.head<2>();
    constexpr double h = 1e-4;
    const auto out = [&](const Vec2& x) { return geometry::distance_outside(outline, x); };
    const Vec2 grad((out(q + Vec2(h, 0)) - out(q - Vec2(h, 0))) / (2 * h),
                    (out(q + Vec2(0, h)) - out(q - Vec2(0, h))) / (2 * h));
    if (!(grad.norm() > 1e-9)) return false;
    const Vec3 inwards(-grad.x() / grad.norm(), -grad.y() / grad.norm(), 0);
    return push_segment(next, j, v->where, inwards, v->by_m);
  });
}

// `path` scored at its planned speeds, kept over `best` when it is better by
// the flight checks and no worse in collision and feasibility.
bool keep_if_better(const cost::CostModel& cost, Path path, ScoredPath& best) {
  const auto speeds = planned_speeds(cost, path);
  const auto c = cost.breakdown(path, speeds);
  const auto rank = [](const cost::CostBreakdown& b) {
    return std::tuple(b.flyable, b.collision_free, b.inside_area, b.feasible, b.above_terrain, b.within_band);
  };
  if (!(rank(c) > rank(best.cost))) return false;
  best.path = std::move(path);
  best.speeds = speeds;
  best.cost = c;
  return true;
}

}  // namespace

ScoredPath repair_clearance(const mission::Mission& m, const cost::CostModel& cost, ScoredPath best) {
  if (best.path.size() < 3) return best;
  // Out of the trees, then into the field, by turns: beside a tree whose
  // r + r_safe reaches past the field's edge (a narrow corridor's), each
  // push can undo the other, and the first alone is never kept.
  Path path = best.path;
  for (int round = 0; round < 4 && !(best.cost.collision_free && best.cost.inside_area); ++round) {
    path = push_into_area(m, cost, push_out_of_trees(m, cost, std::move(path)));
    keep_if_better(cost, path, best);
  }
  // The file's own segments too: the swarm can put a corner inside a trunk
  // (or outside the field) where ArduCopter's blend turns before reaching
  // it (seen on a 2.5 km corridor: a 17 m spike back into a tree). Another
  // WPNAV_RADIUS would fly into it: pushed out, if the flight stays
  // flyable.
  if (best.cost.flyable && !segments_clear(m, cost, best.path)) {
    Path pushed = best.path;
    for (int round = 0; round < 4 && !segments_clear(m, cost, pushed); ++round)
      pushed = push_into_area(m, cost, push_out_of_trees(m, cost, std::move(pushed), true), true);
    const auto speeds = planned_speeds(cost, pushed);
    const auto c = cost.breakdown(pushed, speeds);
    if (c.flyable && segments_clear(m, cost, pushed))
      best = {best.island, std::move(pushed), c, speeds, best.merged_waypoints};
  }
  return best;
}

ScoredPath repair_for_flight(const mission::Mission& m, const cost::CostModel& cost, ScoredPath best) {
  const auto it = m.planner.params.find("repair_band");
  if (it == m.planner.params.end() || it->second == 0 || best.path.size() < 3) return best;
  best = repair_clearance(m, cost, std::move(best));
  if (best.cost.within_band) return best;
  // Ends moved first (no waypoint added); where that does not settle,
  // waypoints at the worst points instead, from the path as it came.
  const Path planned = best.path;
  for (const bool insert_only : {false, true}) {
    Path path = planned;
    for (int pass = 0; pass < 24 && band_pass(m, path, insert_only); ++pass) {
    }
    keep_if_better(cost, std::move(path), best);
    if (best.cost.within_band) break;
  }
  return best;
}

}  // namespace uavplan::planning
