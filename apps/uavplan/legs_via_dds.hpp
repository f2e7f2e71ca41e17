#pragma once
// A mission's legs planned through the planner pool (legs_via_dds.cpp): the
// batch planner plan_legs is given when the mission goes --via dds.
#include <cstddef>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "plan_parts.hpp"
#include "planning_client.hpp"
#include "uavplan/planning/mission_legs.hpp"

namespace uavplan::cli {

/// How often a leg is sent before its last answer stands.
inline constexpr int kLegAttempts = 3;

/// A leg the pool could not plan: the mission's exit code and why.
struct LegFailure : std::runtime_error {
  LegFailure(int code, const std::string& why) : std::runtime_error(why), exit_code(code) {}
  int exit_code;
};

/// What the fan-out did, for the summary.
struct LegFanout {
  std::size_t in_flight = 1;  ///< legs sent at once
  std::mutex mutex;
  std::set<std::string> members;  ///< the planners whose islands gave a leg its best
  int sent_again = 0;             ///< legs sent again (a planner lost, the queue full)
};

/// How many legs of `leg_islands` islands each the pool runs at once (its
/// planners' islands, heard for a moment; at least 1).
[[nodiscard]] std::size_t legs_in_flight(dds::PoolClient& client, int leg_islands);

/// The batch planner that sends legs through `client`; throws LegFailure when
/// a leg gets no plan (after kLegAttempts where the pool was at fault).
[[nodiscard]] planning::LegBatchFn legs_via_dds(dds::PoolClient& client, const PlanArgs& args, LegFanout& fanout);

}  // namespace uavplan::cli
