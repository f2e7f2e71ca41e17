#pragma once
// report.html: one self-contained page a person reads and signs off before
// a flight: the summary, every flight check, the problems and warnings, the
// plots (inline SVG) and the files written. No script, no external resource.
#include <string>
#include <vector>

#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/planner.hpp"

namespace uavplan::cli {

struct ReportInputs {
  const mission::Mission& mission;
  const planning::PlanResult& result;
  std::vector<std::string> problems;
  std::vector<std::string> warnings;
  std::vector<std::string> files;  ///< names in the out folder
  std::string plots_dir;           ///< where top-view.svg etc. are
};

std::string render_report_html(const ReportInputs& in);

}  // namespace uavplan::cli
