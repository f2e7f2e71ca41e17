#pragma once
// report.html's comparison section: the plan beside its energy-ignored twin
// and each OMPL planner, in the world and with the plan's margin.
#include <string>

#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/comparison.hpp"

namespace uavplan::cli {

/// The section (its <h2> included), every figure as comparison.json has it.
std::string comparison_html(const mission::Mission& mission, const planning::Comparison& comparison);

}  // namespace uavplan::cli
