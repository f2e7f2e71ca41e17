#pragma once
// What a person needs before a path goes to a vehicle: which flight check
// failed and where, in the mission's own frame, and the warnings.
#include <optional>
#include <string>
#include <vector>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/planner.hpp"

namespace uavplan::cli {

/// A failed check of cost-model.md section 7 (or the collision and
/// feasibility behind `flyable`), where it fails worst.
struct CheckFinding {
  std::string check;  ///< collision_free, feasible, above_terrain, within_band, inside_area
  std::string where;  ///< the segment, the position (lat/lon for a geodetic mission) and by how much
};

/// How the legs of a path are named: "the leg W2 -> W3", and for a plan's
/// vehicle file the item numbers the GCS lists ("items 4 -> 6 of
/// mission.waypoints"); never the cost model's segment index. A path that
/// is part of a longer file (a leg of a sortie) is named as that file's
/// waypoints and items: its point 0 is the file's point `first`.
struct LegNames {
  std::vector<int> items;  ///< per point of the file's path, its item; empty: no vehicle file
  std::string file = "mission.waypoints";
  std::size_t first = 0;        ///< the path's first point in the file's path
  std::size_t file_points = 0;  ///< points of the file's path; 0: the path's own
  /// Per point of a file read back (evaluate): the row it came from ("line 9,
  /// item 7, NAV_WAYPOINT"), named instead of `items`.
  std::vector<std::string> sources;
  [[nodiscard]] std::string leg(std::size_t segment, std::size_t points) const;
};
/// A plan's names: the items of the vehicle file it writes (geodetic missions).
LegNames plan_leg_names(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c);

/// The obstacle the flight comes closest to, in the one clearance
/// vocabulary: the distance to its surface (a tree's trunk cylinder of
/// radius r, a building's walls) and the margin beyond r + r_safe.
struct ClosestObstacle {
  std::string id;
  bool building = false;
  bool no_fly = false;   ///< the building is a no-fly zone (mission-file.md `no_fly`)
  double radius_m = 0;   ///< r (0 for a building)
  double surface_m = 0;  ///< from the path to its surface (< 0: through it)
  double margin_m = 0;   ///< surface_m - r_safe: beyond r + r_safe (< 0: inside the safety radius)
  std::size_t segment = 0;
};
/// On the flight `c` scored: `holds_s` as that flight was given them
/// (cost::holds_with_stops for a file that stops).
std::optional<ClosestObstacle> closest_obstacle(const mission::Mission& m, const Path& path,
                                                const cost::CostBreakdown& c, const std::vector<double>& holds_s = {});
/// "tree 'T02': 1.65 m from its surface, 1.15 m beyond r + r_safe = 1.40 + 0.50 m, on the leg W2 -> W3 ..."
std::string clearance_text(const mission::Mission& m, const ClosestObstacle& o, const LegNames& names,
                           std::size_t points);

/// The flight's smallest margin beyond r + r_safe, "1.15 m beyond r + r_safe";
/// "- (no obstacles)" for a world with nothing to clear (the margin is infinite).
std::string clearance_margin_text(const mission::Mission& m, double min_clearance_m);

/// One finding per failed check, its worst place. Empty when flyable.
/// `holds_s` (one per point, or empty): where the flight hovers, as the
/// breakdown `c` was taken (a sortie's visit points).
std::vector<CheckFinding> check_findings(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c,
                                         const LegNames& names = {}, const std::vector<double>& holds_s = {});

/// The findings as lines: "within_band: on the leg W2 -> W3 at (...) is 6.00 m above z_max ...".
std::vector<std::string> flyability_problems(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c,
                                             const LegNames& names = {});

/// Warnings that do not stop a flight: a clearance under
/// vehicle.warn_clearance_m. `margin_kept`: the planner searched with that
/// margin (a swarm with option margin, not RRT*, not a path given to
/// evaluate), and only then is that said.
std::vector<std::string> flight_warnings(const mission::Mission& m, const cost::CostBreakdown& c, bool margin_kept);
std::vector<std::string> flight_warnings(const mission::Mission& m, const Path& path, const cost::CostBreakdown& c,
                                         bool margin_kept);
/// Whether the plan's search kept the planning margin: a swarm with option
/// margin on that was not planned again at the hard radius (RRT*, the
/// optimum and a path given to evaluate keep none).
bool planned_with_margin(const mission::Mission& m, const planning::PlanResult& r);

}  // namespace uavplan::cli
