#pragma once
// report.html for a mission of several legs (legs_report.cpp).
#include <string>
#include <vector>

#include "plots.hpp"
#include "run_identity.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/mission_legs.hpp"

namespace uavplan::cli {

struct LegsReportInputs {
  const mission::Mission& mission;
  const planning::MissionPlan& plan;
  const RunIdentity& identity;
  bool energy_ignored = false;
  std::vector<std::string> vehicle_files;  ///< per sortie, when written
  std::vector<std::string> problems;       ///< why it is not flyable, as the terminal says
  std::vector<std::string> files;          ///< names in the out folder
  std::vector<PlotFailure> plot_failures;
  std::string plots_dir;
};

std::string render_legs_report_html(const LegsReportInputs& in);

}  // namespace uavplan::cli
