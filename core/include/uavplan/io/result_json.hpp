#pragma once
// result.json and the `evaluate` output (cost-model.md "Result fields").
#include <nlohmann/json.hpp>

#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/planner.hpp"

namespace uavplan::io {

/// The spec's result fields; +inf becomes null.
nlohmann::json breakdown_to_json(const cost::CostBreakdown& b);
nlohmann::json plan_result_to_json(const mission::Mission& mission, const planning::PlanResult& result);

/// Writes `text` to `path` atomically (temp file + rename): a reader never
/// sees a half-written file. Throws std::runtime_error.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace uavplan::io
