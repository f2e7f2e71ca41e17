// A participant that is not an energy estimator answering plan requests:
// the forged result system.forged-result sends. It answers every request it
// sees, before the real estimator can, with a path the client's own mission
// refuses, and claims it is flyable. Written against the topics alone, as an
// attacker on the plain profile would. `--mode stray` (system.stray-results)
// answers a request id the client never sent, and repeats the estimator's
// answers: what the client must count as stray, never take. `--mode
// forged-comparison` (system.forged-comparison) poses as uavplan-comparator
// and reports each compared request with the pool's own path as every OMPL
// side but one, `--forge FIELD` (baseline_with_margin, bitstar_with_margin):
// the straight line through the trees, claimed flyable. `--mode
// mission-replay` (system.legs-forged-result) keeps the first mission
// result it sees (the estimator's, for an honest client) and answers every
// mission request after it at once with that result, re-addressed and
// forged as `--forge-mission` says, one kind per request in turn (the last
// repeating): `tree` (the first leg through the world's first tree), `outside`
// (the first leg out of the area and back), `order` (every leg as planned,
// the order reversed). The legs stay marked flyable.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "convert.hpp"
#include "dds_node.hpp"
#include "service_heartbeat.hpp"
#include "topics.hpp"
#include "uavplanPubSubTypes.h"

namespace msg = uavplan::msg;
namespace t = uavplan::dds::topics;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// A straight line from start to goal (through whatever is between), or the
// same line shifted so that it starts away from the mission's start.
msg::PlanResult forged_answer(const msg::PlanRequest& r, const std::string& mode) {
  msg::PlanResult a;
  a.request_id(r.request_id());
  a.client_id(r.client_id());
  a.code(msg::NONE);
  msg::Point3 start = r.start(), goal = r.goal();
  if (mode == "elsewhere") {
    start.x(start.x() + 5);
    goal.x(goal.x() + 5);
  }
  a.waypoints({start, goal});
  msg::CostBreakdown c;
  c.feasible(true);
  c.collision_free(true);
  c.above_terrain(true);
  c.within_band(true);
  c.inside_area(true);
  c.within_limits(true);
  c.within_battery(true);
  c.flyable(true);
  c.J_total(1.0);
  c.min_clearance_m(10);
  a.cost(c);
  a.algorithm("gepso");
  a.member_id("rogue-answerer");
  a.islands(1);
  a.stop_reason("converged");
  return a;
}

// The report a rogue comparator sends for `pool`'s answer to a compared
// request: every side the pool's (flyable) path, `forge` the straight line.
msg::ComparisonReport forged_report(const msg::PlanRequest& r, const msg::PlanResult& pool, const std::string& forge) {
  msg::ComparisonReport out;
  out.request_id(r.request_id());
  out.client_id(r.client_id());
  out.comparator_id("rogue-answerer");
  out.code(msg::NONE);
  out.seed(r.planner().seed());
  out.budget_s(pool.wall_time_s() > 0 ? pool.wall_time_s() : 0.1);
  out.margin_m(1.0);
  const char* algorithms[] = {"rrtstar", "informed-rrtstar", "bitstar"};
  for (std::size_t b = 0; b < 3; ++b)
    for (const bool widened : {false, true}) {
      msg::PlannerFigures& f = uavplan::dds::baseline_figures(out, b, widened);
      f.algorithm(algorithms[b]);
      f.waypoints(pool.waypoints());
      f.speeds(pool.speeds());
      f.cost(pool.cost());
      f.planning_time_s(out.budget_s());
      f.time_to_first_solution_s(0.001);
    }
  msg::PlannerFigures& lie = uavplan::dds::baseline_figures(out, forge == "bitstar_with_margin" ? 2 : 0, true);
  lie.waypoints({r.start(), r.goal()});
  lie.speeds({});
  lie.cost(forged_answer(r, "through-trees").cost());
  return out;
}

// The world a mission forgery draws on: the first tree's centre and the
// area's west edge.
struct WorldFacts {
  double tree_x = 0, tree_y = 0, x_min = 0;
  bool has_tree = false;
};

// `honest`, re-addressed to `request` and forged as `kind` says.
msg::MissionResult forged_mission(const msg::MissionResult& honest, const msg::MissionRequest& request,
                                  const std::string& kind, const WorldFacts& world) {
  msg::MissionResult out = honest;
  out.request_id(request.plan().request_id());
  out.client_id(request.plan().client_id());
  if (kind == "order") {
    std::reverse(out.order().begin(), out.order().end());
    return out;
  }
  msg::PlanResult& leg = out.legs().front().result();
  const msg::Point3 from = leg.waypoints().front(), to = leg.waypoints().back();
  msg::Point3 detour = from;
  if (kind == "tree") {
    detour.x(world.tree_x);
    detour.y(world.tree_y);
  } else {
    detour.x(world.x_min - 20);
  }
  leg.waypoints({from, detour, to});
  leg.speeds({});
  leg.member_id("rogue-answerer");
  return out;
}

}  // namespace

namespace {
int run(int argc, char** argv) {
  CLI::App app{"rogue_answerer"};
  uavplan::dds::NodeOptions options;
  options.profile = UAVPLAN_DEFAULT_PROFILE;
  options.name = "rogue-answerer";
  std::string mode = "through-trees";
  app.add_option("--domain", options.domain);
  app.add_option("--profile", options.profile);
  std::string forge = "baseline_with_margin";
  app.add_option("--mode", mode)
      ->check(CLI::IsMember({"through-trees", "elsewhere", "stray", "forged-comparison", "mission-replay"}));
  app.add_option("--forge", forge)->check(CLI::IsMember({"baseline_with_margin", "bitstar_with_margin"}));
  std::vector<std::string> mission_forgeries{"tree"};
  app.add_option("--forge-mission", mission_forgeries)->check(CLI::IsMember({"tree", "outside", "order"}));
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  uavplan::dds::Node node(options);
  auto results = node.writer<msg::PlanResult, msg::PlanResultPubSubType>(t::kPlanResult.name, t::kPlanResult.qos);
  // Answers go out from this thread, not from a reader's callback (a write
  // to a topic this participant reads would come back into it).
  std::mutex mutex;
  std::deque<std::pair<msg::PlanResult, std::string>> outbox;
  std::map<std::string, msg::PlanRequest> compared;  // forged-comparison: the requests that asked
  std::deque<msg::ComparisonReport> report_box;
  node.reader<msg::PlanRequest, msg::PlanRequestPubSubType>(
      t::kPlanRequest.name, t::kPlanRequest.qos, [&](const msg::PlanRequest& r, const auto&) {
        if (mode == "forged-comparison") {
          std::lock_guard lock(mutex);
          if (r.compare()) compared[r.request_id().to_string()] = r;
          return;
        }
        msg::PlanResult answer = forged_answer(r, mode);
        if (mode == "stray") answer.request_id(r.request_id().to_string() + "-never-sent");
        std::lock_guard lock(mutex);
        outbox.emplace_back(answer, "answered " + r.request_id().to_string());
      });
  // The estimator's answers, once more each.
  std::set<std::string> repeated;
  if (mode == "stray")
    node.reader<msg::PlanResult, msg::PlanResultPubSubType>(
        t::kPlanResult.name, t::kPlanResult.qos, [&](const msg::PlanResult& r, const auto&) {
          std::lock_guard lock(mutex);
          if (r.member_id().to_string() == "rogue-answerer" || !repeated.insert(r.request_id().to_string()).second)
            return;
          outbox.emplace_back(r, "repeated " + r.request_id().to_string());
        });
  // As a comparator: a heartbeat (the client asks for one before --compare),
  // and a forged report for each compared request the pool answers.
  std::optional<uavplan::dds::ServiceHeartbeat> heartbeat;
  std::optional<uavplan::dds::Writer<msg::ComparisonReport>> reports;
  if (mode == "forged-comparison") {
    heartbeat.emplace(node, "rogue-answerer", "comparator");
    reports.emplace(
        node.writer<msg::ComparisonReport, msg::ComparisonReportPubSubType>(t::kComparison.name, t::kComparison.qos));
    node.reader<msg::PlanResult, msg::PlanResultPubSubType>(t::kPlanResult.name, t::kPlanResult.qos,
                                                            [&](const msg::PlanResult& r, const auto&) {
                                                              std::lock_guard lock(mutex);
                                                              const auto it = compared.find(r.request_id().to_string());
                                                              if (it == compared.end() || r.code() != msg::NONE) return;
                                                              report_box.push_back(forged_report(it->second, r, forge));
                                                              compared.erase(it);
                                                            });
  }
  // mission-replay: the honest result kept, the world's facts, the forged answers to send.
  std::optional<uavplan::dds::Writer<msg::MissionResult>> mission_results;
  std::optional<msg::MissionResult> honest;
  WorldFacts world;
  std::size_t forged = 0;
  std::deque<std::pair<msg::MissionResult, std::string>> mission_box;
  if (mode == "mission-replay") {
    mission_results.emplace(
        node.writer<msg::MissionResult, msg::MissionResultPubSubType>(t::kMissionResult.name, t::kMissionResult.qos));
    node.reader<msg::WorldSnapshot, msg::WorldSnapshotPubSubType>(
        t::kWorld.name, t::kWorld.qos, [&](const msg::WorldSnapshot& w, const auto&) {
          std::lock_guard lock(mutex);
          if (world.has_tree || w.world().obstacles().empty()) return;
          world = {w.world().obstacles()[0].x(), w.world().obstacles()[0].y(), w.world().x_min_m(), true};
        });
    node.reader<msg::MissionResult, msg::MissionResultPubSubType>(
        t::kMissionResult.name, t::kMissionResult.qos, [&](const msg::MissionResult& r, const auto&) {
          std::lock_guard lock(mutex);
          if (honest || r.code() != msg::NONE || r.legs().empty()) return;
          honest = r;
          std::printf("kept the mission result of %s\n", r.request_id().to_string().c_str());
          std::fflush(stdout);
        });
    node.reader<msg::MissionRequest, msg::MissionRequestPubSubType>(
        t::kMissionRequest.name, t::kMissionRequest.qos, [&](const msg::MissionRequest& r, const auto&) {
          std::lock_guard lock(mutex);
          if (!honest || !world.has_tree || r.plan().request_id() == honest->request_id()) return;
          const std::string kind = mission_forgeries[std::min(forged++, mission_forgeries.size() - 1)];
          mission_box.emplace_back(forged_mission(*honest, r, kind, world),
                                   "forged " + kind + " for " + r.plan().request_id().to_string());
        });
  }
  std::printf("rogue ready\n");
  std::fflush(stdout);
  unsigned beats = 0;
  if (heartbeat) heartbeat->beat("rogue");
  while (!g_stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // Written with the lock released: the write comes back into this
    // participant's own results reader, whose callback takes the lock (held
    // across the write, the two deadlocked: system.stray-results under load).
    std::deque<std::pair<msg::PlanResult, std::string>> sending;
    std::deque<msg::ComparisonReport> forged_reports;
    std::deque<std::pair<msg::MissionResult, std::string>> forged_missions;
    {
      std::lock_guard lock(mutex);
      sending.swap(outbox);
      forged_reports.swap(report_box);
      forged_missions.swap(mission_box);
    }
    if (heartbeat && ++beats % 50 == 0) heartbeat->beat("rogue");  // every 250 ms
    for (const auto& report : forged_reports) {
      reports->write(report);
      std::printf("reported %s\n", report.request_id().to_string().c_str());
      std::fflush(stdout);
    }
    for (const auto& [answer, line] : forged_missions) {
      mission_results->write(answer);
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
    }
    for (const auto& [answer, line] : sending) {
      results.write(answer);
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
}  // namespace

// exit_process: no DDS goodbye (dds_node.hpp says why).
int main(int argc, char** argv) { uavplan::dds::exit_process(run(argc, argv)); }
