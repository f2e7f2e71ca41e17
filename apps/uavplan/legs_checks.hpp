#pragma once
// What is wrong with a mission of several legs, and where, named as the
// files that are flown name it: a leg's waypoints and items are those of
// its sortie's file (mission-2.waypoints), not of the leg alone. One place
// for the summary, --json, report.html and `evaluate` of a result.json.
#include <optional>
#include <string>
#include <vector>

#include "flight_report.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/mission_legs.hpp"

namespace uavplan::cli {

/// The file sortie `k` (0-based) of `sorties` is written to: mission.EXT
/// for one sortie, mission-K.EXT for each of several.
std::string sortie_file(std::size_t k, std::size_t sorties, const char* ext);

/// The names in a sortie's vehicle file `file` of `path` flown at `speeds`
/// (as to_qgc_wpl writes it): items for a geodetic mission.
LegNames sortie_names(const mission::Mission& m, const Path& path, const std::vector<double>& speeds,
                      const std::string& file);

/// Sortie `s`'s flight as a mission of its own (from its first point to its last).
mission::Mission sortie_mission(const mission::Mission& m, const planning::Sortie& sortie);

/// The failed checks of a sortie's whole flight (holds included), each at
/// its worst place, named in `names`.
std::vector<CheckFinding> sortie_findings(const mission::Mission& m, const planning::Sortie& sortie,
                                          const LegNames& names);

/// One thing that keeps a mission of several legs from flying.
struct MissionProblem {
  std::string subject;  ///< "leg 2 (P1 -> P2)" or "sortie 1"
  std::string check;    ///< a flight check, flyable, or visit_reached
  std::string where;
  std::size_t sortie = 0;                  ///< 1-based
  std::optional<std::size_t> leg;          ///< 1-based, as the summary numbers the legs; none: the sortie's
  [[nodiscard]] std::string text() const;  ///< the line the terminal and the report say
};

/// A leg's failed checks and warnings, checked in the leg's own mission and
/// named in its sortie's file.
struct LegFindings {
  std::vector<CheckFinding> problems;
  std::vector<std::string> warnings;
};
LegFindings leg_findings(const mission::Mission& m, const planning::MissionPlan& plan, std::size_t sortie,
                         std::size_t position);

/// Why the mission is not flyable: each leg's and each sortie's problems.
std::vector<MissionProblem> mission_problems(const mission::Mission& m, const planning::MissionPlan& plan);

/// Every leg's warnings, as "leg 2 (P1 -> P2): clearance ...".
std::vector<std::string> mission_warnings(const mission::Mission& m, const planning::MissionPlan& plan);

}  // namespace uavplan::cli
