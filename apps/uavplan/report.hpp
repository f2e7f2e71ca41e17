#pragma once
// report.html: one self-contained page a person reads and signs off before
// a flight: what was planned, by what, from which file (its SHA-256); every
// cost term and flight check, each failed check where it fails worst; the
// waypoints with their altitudes and legs; the plots (inline SVG), the files
// and a sign-off block. No script, no external resource; prints on A4.
#include <optional>
#include <string>
#include <vector>

#include "flight_report.hpp"
#include "plots.hpp"
#include "run_identity.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/planner.hpp"

namespace uavplan::cli {

struct ReportInputs {
  const mission::Mission& mission;
  const planning::PlanResult& result;
  const RunIdentity& identity;
  std::vector<CheckFinding> findings;  ///< the worst place of each failed check
  std::vector<std::string> warnings;
  std::vector<std::string> files;  ///< names in the out folder
  std::vector<PlotFailure> plot_failures;
  std::string plots_dir;                             ///< where top-view.svg etc. are
  std::optional<std::string> vehicle_file;           ///< the .waypoints written, if any
  int merged_waypoints = 0;                          ///< closer than vehicle.wp_radius_m, merged before writing
  std::optional<std::string> speed_note;             ///< what the best single speed would save, for a fixed-speed plan
  std::optional<std::string> clearance;              ///< the closest obstacle, named (clearance_text)
  const planning::Comparison* comparison = nullptr;  ///< --compare's, for its section; null: none
};

std::string render_report_html(const ReportInputs& in);

/// `v` printed with `fmt` ("-" when not finite), and a two-cell table row:
/// what every report's tables are made of.
std::string report_fixed(double v, const char* fmt);
std::string report_row(const std::string& name, const std::string& value);
/// A row per file the mission read beside it, with its SHA-256.
std::string input_rows(const RunIdentity& id);

/// The sections a report of several sorties shares with a plan's: the
/// flight checks of breakdown `c` with each failed one's worst place; the
/// waypoints of `path` with their three altitudes (`stem`: the vehicle
/// files' name, "mission" or "mission-2"; `holds_s`: the seconds hovered at
/// each point); the files, each with what opens it.
std::string checks_table_html(const mission::Mission& m, const cost::CostBreakdown& c,
                              const std::vector<CheckFinding>& findings);
std::string waypoint_table_html(const mission::Mission& m, const Path& path, const std::vector<double>& speeds,
                                const std::string& stem, const std::vector<double>& holds_s = {});
std::string files_table_html(const std::vector<std::string>& files);

/// The reports' one style sheet (A4 print included).
extern const char* const kReportStyle;
/// `file`'s <svg> element, for inlining; empty when unreadable or scripted.
std::string inline_svg(const std::string& file);

}  // namespace uavplan::cli
