#pragma once
// result.json and the `evaluate` output (cost-model.md "Result fields").
#include <nlohmann/json.hpp>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/planner.hpp"

namespace uavplan::io {

/// What an operator signs off beside the checks, the same in result.json
/// and report.html (issue 31).
struct SignOffFigures {
  double battery_margin_to_reserve_J = 0;  ///< E_max (1 - reserve) - E: what is left before the reserve
  std::string wind;                        ///< "calm assumed", or "4 m/s from 270 deg"
  double takeoff_s = 0;                    ///< the climb from the ground to the start height
  double landing_s = 0;                    ///< the LAND from the goal height to the ground
  double total_time_s = 0;                 ///< take-off + the path as flown + landing
  /// Take-off and landing at hover power (a floor: the climb draws more):
  /// what the battery spends beyond energy_J, which is the path's alone.
  double takeoff_landing_J = 0;
  double battery_left_percent = 0;  ///< after take-off, the path and landing
  std::string time_includes;        ///< what total_time_s counts, in words
};
SignOffFigures sign_off_figures(const mission::Mission& mission, const cost::CostBreakdown& b);

/// The spec's result fields; +inf becomes null.
nlohmann::json breakdown_to_json(const cost::CostBreakdown& b);
/// result.json: the breakdown, the sign-off figures, and `warnings`,
/// `problems` and `notes` as the terminal prints them.
nlohmann::json plan_result_to_json(const mission::Mission& mission, const planning::PlanResult& result,
                                   const std::vector<std::string>& warnings = {},
                                   const std::vector<std::string>& problems = {});

/// Writes `text` to `path` atomically (temp file + rename): a reader never
/// sees a half-written file. Throws std::runtime_error.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace uavplan::io
