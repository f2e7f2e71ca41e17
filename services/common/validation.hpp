#pragma once
// What every service checks of a received sample before acting on it: the
// IDL's limits (Fast DDS does not enforce them), finite numbers, ranges, and
// the mission rules that give a request its typed error code.
#include <optional>
#include <string>

#include "uavplan.h"

namespace uavplan::dds {

struct Rejection {
  msg::ErrorCode code = msg::INVALID_REQUEST;
  std::string message;
};

std::optional<Rejection> check_world(const msg::WorldData& world);
/// Everything about a request that does not need the world.
std::optional<Rejection> check_request(const msg::PlanRequest& request);
/// A pool member's assignment: its request, its world, its prepared routes.
std::optional<Rejection> check_assignment(const msg::PlanAssignment& assignment);
/// Start and goal against the world: START_OUTSIDE_MAP ... GOAL_OCCUPIED.
std::optional<Rejection> check_endpoints(const msg::PlanRequest& request, const msg::WorldData& world);
/// A mission's own part (its points, order, hold) beside check_request of its plan.
std::optional<Rejection> check_mission_request(const msg::MissionRequest& request);
/// A mission's answer, as the client takes it: its legs' nodes in range.
std::optional<Rejection> check_mission_result(const msg::MissionResult& result, std::size_t points);
std::optional<Rejection> check_migrants(const msg::MigrantBatch& batch, std::size_t dimension, std::size_t islands);
std::optional<Rejection> check_candidate(const msg::IslandCandidate& candidate, std::size_t dimension);
/// A comparator's report (code NONE) before its paths are re-checked: a
/// budget and margin in range, each side the planner its field names (the
/// sides a comparator does not run empty), speeds that fit the waypoints.
std::optional<Rejection> check_comparison_report(const msg::ComparisonReport& report);

}  // namespace uavplan::dds
