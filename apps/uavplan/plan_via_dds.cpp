// Planning through the DDS pool: one request or many, the comparator's
// baseline and the energy-ignored twin, the result re-checked where it lands.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>

#include <atomic>
#include <csignal>
#include <thread>

#include "commands.hpp"
#include "convert.hpp"
#include "flight_report.hpp"
#include "landed_comparison.hpp"
#include "output_stage.hpp"
#include "plan_parts.hpp"
#include "planning_client.hpp"
#include "plots.hpp"
#include "progress_bar.hpp"
#include "report.hpp"
#include "run_identity.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/gis_layers.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/energy_optimum.hpp"
#include "uavplan/planning/landing_check.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/speed_choice.hpp"
#include "uavplan/planning/waypoint_acceptance.hpp"

namespace uavplan::cli {

namespace {

// Rule 4's one line: what came from `sender` does not hold against this
// process's own mission (planning::recheck_landed said why).
void say_it_does_not_hold(const char* what, const std::string& sender, const std::string& where,
                          const std::string& why) {
  std::fprintf(stderr, "uavplan: %s from '%s'%s does not hold against this mission: %s\n", what,
               io::printable(sender).c_str(), where.c_str(), why.c_str());
}

// Where the request stands in the estimator's queue, as it changes (stderr).
void say_queue_status(const msg::PlanStatus& s, bool json) {
  if (json) return;
  if (s.state() == msg::REQUEST_QUEUED)
    std::fprintf(stderr, "uavplan: queued: position %u of %u (up to %.0f s more)\n", s.position(), s.queued(),
                 s.queue_left_s());
  else if (s.state() == msg::REQUEST_ADMITTED)
    std::fprintf(stderr, "uavplan: admitted: %u island(s), deadline %.1f s\n", s.islands(), s.deadline_s());
}

// "2 of 4 islands answered (0, 1)": a partial answer's islands.
std::string islands_answered(const msg::PlanResult& r) {
  std::string list;
  for (const auto island : r.answered_islands()) list += (list.empty() ? "" : ", ") + std::to_string(island);
  return std::to_string(r.answered_islands().size()) + " of " + std::to_string(r.islands_assigned()) +
         " islands answered (" + list + ")";
}

// The comparator's report as a core Comparison; nullopt (said why) when it
// has none for us.
std::optional<planning::Comparison> await_comparison(dds::PoolClient& client, const msg::PlanResult& r,
                                                     const mission::Mission& m, const planning::PlanResult& planned) {
  // The pool's answer and then each OMPL run at up to the pool's time, one
  // after another on a comparator of one core (--jobs 1), and slack; but no
  // longer than a comparator is heard: with none left no report will come.
  const auto wait =
      std::chrono::duration<double>(m.planner.deadline_s * (1 + 2 * planning::kBaselineAlgorithms.size())) +
      std::chrono::seconds(15);
  const auto until = std::chrono::steady_clock::now() + wait;
  std::optional<msg::ComparisonReport> report;
  while (!(report = client.comparison(str(r.request_id()), std::chrono::milliseconds(500))) &&
         std::chrono::steady_clock::now() < until && client.wait_for_service("comparator", std::chrono::seconds(1))) {
  }
  if (!report) {
    std::fprintf(stderr, "uavplan: no comparison report came (is uavplan-comparator still running?)\n");
    return std::nullopt;
  }
  if (report->code() != msg::NONE) {
    std::fprintf(stderr, "uavplan: comparison: %s: %s\n", dds::to_string(report->code()),
                 str(report->message()).c_str());
    return std::nullopt;
  }
  // Every OMPL path in it re-checked against this mission (landed_comparison.hpp).
  auto landed = dds::land_comparison(*report, m, planned);
  if (!landed.comparison)
    say_it_does_not_hold(("comparison: " + landed.side).c_str(), str(report->comparator_id()), "", landed.disagreement);
  return std::move(landed.comparison);
}

// The energy-ignored twin of a plan through the pool; nullopt (said why) if
// the pool gave none.
std::optional<planning::PlanResult> plan_energy_ignored_via_dds(dds::PoolClient& client, const mission::Mission& m) {
  const auto twin = client.plan(m, {true, false, 0}, {}, g_cancel).result;
  if (twin.code() != msg::NONE && twin.code() != msg::NO_VALID_PATH) {
    std::fprintf(stderr, "uavplan: the energy-ignored plan: %s: %s\n", dds::to_string(twin.code()),
                 str(twin.message()).c_str());
    return std::nullopt;
  }
  auto r = dds::plan_result_from_msg(twin);
  // Re-checked here, and scored energy-aware to be comparable with the other columns.
  const auto landed = planning::recheck_landed(m, r);
  if (!landed.disagreement.empty()) {
    say_it_does_not_hold("the energy-ignored plan", str(twin.member_id()), "", landed.disagreement);
    return std::nullopt;
  }
  r.energy_ignored = true;
  return r;
}

// --algorithm default left the choice to the pool: record what it ran (the
// preset's options included), so that result.json reproduces in process.
void record_pool_choice(const msg::PlanResult& r, mission::Mission& m) {
  if (!m.planner.algorithm.empty()) return;
  m.planner.algorithm = str(r.algorithm());
  if (!str(r.preset()).empty()) m.planner = planning::with_preset(m.planner, str(r.preset()), true);
}

}  // namespace

// The exit code a request's error code means to the caller (the one mapping).
int exit_code_for(msg::ErrorCode code) {
  switch (code) {
    case msg::NONE:
      return kSuccess;
    case msg::NO_VALID_PATH:
      return kNoFeasiblePath;
    case msg::INVALID_REQUEST:
    case msg::START_OUTSIDE_MAP:
    case msg::GOAL_OUTSIDE_MAP:
    case msg::START_OCCUPIED:
    case msg::GOAL_OCCUPIED:
    case msg::INVALID_PLANNER:
      return kBadInput;
    case msg::CANCELED:
      return kCanceled;
    default:
      return kSystemError;  // NO_WORLD, NO_PLANNERS, TIMEOUT
  }
}

std::string likely_cause(const PlanArgs& args, const std::string& world_note) {
  // A path planned in the world model's world of this name (said before)
  // need not hold in this mission's. Only where no such difference explains
  // it, someone else's answer may.
  if (!world_note.empty())
    return "(it was planned in the world model's world of this name, which differs from this mission's: make this "
           "mission's world the world model's own with `uavplan set-world " +
           io::printable(args.mission) + "`, or give the mission another name)";
  return "(a participant on domain " + std::to_string(args.node.domain) +
         " that is not a uavplan service may be answering requests)";
}

// Plans through the running services; fills `result` when a path came back,
// and `comparison` when --compare got one.
int plan_via_dds(const PlanArgs& args, mission::Mission& m, planning::PlanResult& result,
                 std::optional<planning::Comparison>& comparison, std::string& planned_by) {
  dds::PoolClient client(args.node);
  if (args.compare && !client.wait_for_service("comparator", std::chrono::seconds(3))) {
    std::fprintf(stderr, "uavplan: --compare: no uavplan-comparator is running on domain %d\n", args.node.domain);
    result = {};  // nothing of it is kept
    return kSystemError;
  }
  ProgressBar bar(m.planner.algorithm.empty() ? "pool default" : m.planner.algorithm, m.planner.iterations);
  std::signal(SIGINT, on_interrupt);  // Ctrl-C cancels the request rather than killing the client
  std::thread canceller;
  if (args.cancel_after_ms > 0)
    canceller = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(args.cancel_after_ms));
      g_cancel.store(true);
    });
  const auto sent = std::chrono::steady_clock::now();
  const auto outcome = client.plan(
      m, {args.energy_ignored, args.compare, args.max_queue_s}, [&](int t, int, double best) { bar.update(t, best); },
      g_cancel, [&](const msg::PlanStatus& s) { say_queue_status(s, args.json); });
  if (canceller.joinable()) canceller.join();
  bar.finish();
  const auto& r = outcome.result;
  if (!outcome.world_note.empty())
    std::fprintf(stderr, "uavplan: planned in the world model's world (v%llu), not the mission's: %s\n",
                 static_cast<unsigned long long>(outcome.world_version), io::printable(outcome.world_note).c_str());
  // No path at all (no route exists): nothing to re-check or write.
  if (r.code() == msg::NO_VALID_PATH && r.waypoints().empty()) {
    std::fprintf(stderr, "uavplan: %s\n", io::printable(str(r.message())).c_str());
    return kNoFeasiblePath;
  }
  if (r.code() != msg::NONE && r.code() != msg::NO_VALID_PATH) {
    std::fprintf(stderr, "uavplan: %s: %s\n", dds::to_string(r.code()), io::printable(str(r.message())).c_str());
    if (r.code() == msg::CANCELED)
      std::fprintf(stderr, "uavplan: canceled %.0f ms after the request\n",
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count() -
                       args.cancel_after_ms);
    return exit_code_for(r.code());
  }
  result = dds::plan_result_from_msg(r);
  result.energy_ignored = args.energy_ignored;
  // Rule 4: the verdict that decides the vehicle file is this process's own.
  const auto landed = planning::recheck_landed(m, result);
  if (!landed.disagreement.empty()) {
    const std::string cause = likely_cause(args, outcome.world_note);
    say_it_does_not_hold("the result", str(r.member_id()), " (island " + std::to_string(r.island()) + ")",
                         landed.disagreement + "; no file is written " + cause);
    result = {};  // nothing of it is kept
    return kSystemError;
  }
  if (client.stray_results() > 0)
    std::fprintf(stderr,
                 "uavplan: %d result(s) for this client answered no request it sent, or one twice (a participant on "
                 "domain %d that is not the energy estimator answers requests?)\n",
                 client.stray_results(), args.node.domain);
  record_pool_choice(r, m);
  char served[400];
  std::snprintf(served, sizeof served, "%s island %u (world v%llu%s)%s%s", str(r.member_id()).c_str(), r.island(),
                static_cast<unsigned long long>(outcome.world_version), outcome.pushed_world ? ", pushed" : "",
                str(r.stop_reason()) == "partial" ? ", partial: " : "",
                str(r.stop_reason()) == "partial" ? islands_answered(r).c_str() : "");
  planned_by = std::string("the planner pool over DDS (domain ") + std::to_string(args.node.domain) + "): " + served;
  if (!args.json) std::printf("served by   %s\n", served);
  if (args.compare) {
    comparison = await_comparison(client, r, m, result);
    if (!comparison) return kSystemError;
    // After RRT* has run, so that the two do not share the cores.
    if (!args.energy_ignored) comparison->energy_ignored = plan_energy_ignored_via_dds(client, m);
  }
  return kSuccess;
}

// --requests N: N requests at once from one client, each with its own seed;
// outputs in DIR/request-I/. Prints one line per request and a tally.
int plan_many_via_dds(const PlanArgs& args, const mission::Mission& m) {
  dds::PoolClient client(args.node);
  std::vector<dds::PlanOutcome> outcomes(static_cast<std::size_t>(args.requests));
  std::vector<std::thread> threads;
  std::atomic<bool> never{false};
  for (int i = 0; i < args.requests; ++i)
    threads.emplace_back([&, i] {
      mission::Mission mi = m;
      mi.planner.seed += static_cast<std::uint64_t>(i);
      outcomes[static_cast<std::size_t>(i)] =
          client.plan(mi, {args.energy_ignored, false, args.max_queue_s}, {}, never);
    });
  for (auto& t : threads) t.join();
  int worst = kSuccess, answered = 0;
  for (int i = 0; i < args.requests; ++i) {
    const auto& r = outcomes[static_cast<std::size_t>(i)].result;
    answered += r.code() != msg::TIMEOUT;
    std::printf("request %d %s %s %.4f\n", i, str(r.request_id()).c_str(), dds::to_string(r.code()),
                r.cost().J_total());
    worst = std::max(worst, exit_code_for(r.code()));
    if (r.code() == msg::NONE || r.code() == msg::NO_VALID_PATH) {
      mission::Mission mi = m;
      mi.planner.seed += static_cast<std::uint64_t>(i);
      const std::string dir = args.out + "/request-" + std::to_string(i);
      std::filesystem::create_directories(dir);
      const planning::PlanResult plan = dds::plan_result_from_msg(r);
      io::write_file_atomically(
          dir + "/result.json",
          io::plan_result_to_json(
              mi, plan, flight_warnings(mi, plan.path, plan.cost, planned_with_margin(mi, plan)),
              flyability_problems(mi, plan.path, plan.cost, plan_leg_names(mi, plan.path, plan.cost)))
                  .dump(2) +
              "\n");
    }
  }
  std::printf("requests %d, answered %d, stray or duplicate results %d\n", args.requests, answered,
              client.stray_results());
  return client.stray_results() > 0 ? kSystemError : worst;
}

}  // namespace uavplan::cli
