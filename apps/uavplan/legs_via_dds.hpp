#pragma once
// A mission of several legs planned through the planner pool
// (legs_via_dds.cpp): one MissionRequest; the estimator fans the legs out.
#include <optional>

#include "plan_parts.hpp"
#include "uavplan/planning/mission_legs.hpp"

namespace uavplan::cli {

/// The mission planned through the pool, its legs re-checked here and its
/// order and sorties rebuilt from them as in one process (rule 4); nullopt
/// with `code` set (and said why) when there is no plan. `planned_by` gets
/// who planned it.
std::optional<planning::MissionPlan> plan_legs_through_pool(const PlanArgs& args, const mission::Mission& m, int& code,
                                                            std::string& planned_by);

}  // namespace uavplan::cli
