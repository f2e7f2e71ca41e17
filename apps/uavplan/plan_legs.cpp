// `uavplan plan` for a mission of several legs (planning/mission_legs.hpp):
// the legs planned in this process, one vehicle file per sortie, written
// only when every sortie is flyable as ArduCopter flies its file.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "commands.hpp"
#include "legs_via_dds.hpp"
#include "output_stage.hpp"
#include "plan_parts.hpp"
#include "uavplan/io/autopilot_params.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/planning/mission_legs.hpp"

namespace uavplan::cli {

namespace {

// The legs planned in this process, one after another.
planning::MissionPlan plan_legs_here(const PlanArgs& args, const mission::Mission& m) {
  const optim::Termination termination;
  // Progress on a terminal only: a log gets the summary.
  const bool tty = isatty(fileno(stderr)) != 0;
  auto plan = planning::plan_legs(
      m, {args.energy_ignored}, termination, [tty](std::size_t leg, std::size_t legs, int t, double best) {
        if (tty && t % 10 == 0)
          std::fprintf(stderr, "\rleg %zu of %zu  iteration %d  J %.3f   ", leg + 1, legs, t, best);
      });
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  return plan;
}

// The legs planned through the pool (legs_via_dds.hpp); nullopt with the
// exit code when one got no plan.
std::optional<planning::MissionPlan> plan_legs_through_pool(const PlanArgs& args, const mission::Mission& m,
                                                            int& code) {
  dds::PoolClient client(args.node);
  std::signal(SIGINT, on_interrupt);  // Ctrl-C cancels the legs in flight rather than killing the client
  std::thread canceller;
  if (args.cancel_after_ms > 0)
    canceller = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(args.cancel_after_ms));
      g_cancel.store(true);
    });
  LegFanout fanout;
  fanout.in_flight = legs_in_flight(client, m.planner.islands);
  std::optional<planning::MissionPlan> plan;
  try {
    plan = planning::plan_legs(m, {args.energy_ignored}, legs_via_dds(client, args, fanout));
  } catch (const LegFailure& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    code = e.exit_code;
  }
  if (canceller.joinable()) canceller.join();
  if (!plan) return std::nullopt;
  std::string members;
  for (const auto& name : fanout.members) members += (members.empty() ? "" : ", ") + io::printable(name);
  if (!args.json)
    std::printf("served by   the planner pool over DDS (domain %d): legs from %s, %zu at once%s\n", args.node.domain,
                members.c_str(), fanout.in_flight,
                fanout.sent_again > 0 ? (", " + std::to_string(fanout.sent_again) + " sent again").c_str() : "");
  return plan;
}

}  // namespace

int plan_mission_legs(const PlanArgs& args, const mission::Mission& m, RunIdentity& id) {
  if (args.compare) {
    std::fprintf(stderr, "uavplan: --compare takes a mission of one leg\n");
    return kBadInput;
  }
  if (args.via == "dds" && args.requests > 1) {
    std::fprintf(stderr, "uavplan: --requests takes a mission of one leg\n");
    return kBadInput;
  }
  if (m.planner.algorithm.empty() && args.via != "dds") {
    std::fprintf(stderr, "uavplan: --algorithm default needs --via dds (the pool keeps the default)\n");
    return kBadInput;
  }
  planning::MissionPlan plan;
  if (args.via == "dds") {
    int code = kSystemError;
    auto through_pool = plan_legs_through_pool(args, m, code);
    if (!through_pool) return code;
    plan = std::move(*through_pool);
    id.planned_by = "the planner pool over DDS (domain " + std::to_string(args.node.domain) + "), a request per leg";
  } else {
    plan = plan_legs_here(args, m);
    id.planned_by = "this process, leg after leg";
  }
  return write_legs_outputs(args, m, plan, id);
}

}  // namespace uavplan::cli
