// A mission of several legs through the planner pool (issue 30): one
// MissionRequest to the estimator, which chooses the order, fans the legs
// out across the pool's planners and plans again a leg lost with its
// planner. Its answer carries every leg it had planned: each is re-checked
// here against this process's own mission (rule 4), and the order and the
// sorties are rebuilt from them by the same code as in one process, so that
// the estimator's choice is checked too and the files are this process's.
#include "legs_via_dds.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <set>
#include <thread>

#include "commands.hpp"
#include "convert.hpp"
#include "flight_report.hpp"
#include "planning_client.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/planning/landing_check.hpp"
#include "validation.hpp"

namespace uavplan::cli {

namespace {

// A leg the rebuilt plan asks for that the estimator's answer lacks.
struct MissingLeg : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The estimator's progress: a line per leg planned (stderr), and on a
// terminal the legs in flight.
class LegLines {
 public:
  LegLines(const mission::Mission& m, bool tty) : m_(m), tty_(tty) {}
  void operator()(const msg::MissionProgress& p) {
    heard_ = true;
    const std::string leg = "leg " + std::to_string(p.leg() + 1) + " (" +
                            io::printable(planning::node_name(m_, p.from_node())) + " -> " +
                            io::printable(planning::node_name(m_, p.to_node())) + ")";
    if (tty_) std::fprintf(stderr, "\r%78s\r", "");
    if (p.planned())
      std::fprintf(stderr, "uavplan: %s: J %.3f by %s (%u planned)\n", leg.c_str(), p.J_total(),
                   io::printable(str(p.member_id())).c_str(), p.legs_planned());
    else if (tty_)
      std::fprintf(stderr, "%-78.78s",
                   ("legs: " + std::to_string(p.legs_planned()) + " planned, " + std::to_string(p.legs_in_flight()) +
                    " in flight, sent " + leg)
                       .c_str());
  }
  ~LegLines() {
    if (tty_) std::fprintf(stderr, "\r%78s\r", "");
  }
  /// Whether the estimator said anything of a leg (the mission was taken).
  [[nodiscard]] bool heard() const { return heard_; }

 private:
  const mission::Mission& m_;
  bool tty_;
  bool heard_ = false;
};

// How long a mission waits for the estimator's turn when --queue-wait does
// not say: the estimator's default bound for a request's wait in its queue.
constexpr double kMissionTurnWaitS = 30;

}  // namespace

std::optional<planning::MissionPlan> plan_legs_through_pool(const PlanArgs& args, const mission::Mission& m, int& code,
                                                            std::string& planned_by) {
  dds::PoolClient client(args.node);
  std::signal(SIGINT, on_interrupt);  // Ctrl-C cancels the mission rather than killing the client
  std::thread canceller;
  if (args.cancel_after_ms > 0)
    canceller = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(args.cancel_after_ms));
      g_cancel.store(true);
    });
  dds::WorldPlannedIn world;
  msg::MissionResult r;
  {
    LegLines lines(m, isatty(fileno(stderr)) != 0 && !args.json);
    // An estimator at its bound of missions answers BUSY at once ("send it
    // again later"): sent again, as long as a request of one leg would wait
    // in its queue (--queue-wait, else the estimator's default), so that a
    // GCS among many gets its turn rather than an error.
    const auto began = std::chrono::steady_clock::now();
    const double budget_s = args.max_queue_s > 0 ? args.max_queue_s : kMissionTurnWaitS;
    for (double pause_s = 0.5;; pause_s = std::min(2 * pause_s, 4.0)) {
      r = client.plan_mission(m, {args.energy_ignored, false, args.max_queue_s}, std::ref(lines), g_cancel, world);
      const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      if (r.code() != msg::BUSY || lines.heard() || g_cancel || waited_s + pause_s > budget_s) break;
      std::fprintf(stderr, "uavplan: %s; sending it again in %.1f s (waited %.0f of %.0f s)\n",
                   io::printable(str(r.message())).c_str(), pause_s, waited_s, budget_s);
      for (auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(pause_s);
           !g_cancel && std::chrono::steady_clock::now() < until;)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  if (canceller.joinable()) canceller.join();
  if (!world.note.empty())
    std::fprintf(stderr, "uavplan: planned in the world model's world (v%llu), not the mission's: %s\n",
                 static_cast<unsigned long long>(world.version), io::printable(world.note).c_str());
  if (r.code() != msg::NONE) {
    std::fprintf(stderr, "uavplan: %s: %s\n", dds::to_string(r.code()), io::printable(str(r.message())).c_str());
    code = exit_code_for(r.code());
    return std::nullopt;
  }
  const auto refuse = [&](const std::string& why) {
    std::fprintf(stderr,
                 "uavplan: the mission's answer does not hold against this mission: %s; no file is written %s\n",
                 io::printable(why).c_str(), likely_cause(args, world.note).c_str());
    code = kSystemError;
    return std::nullopt;
  };
  if (const auto bad = dds::check_mission_result(r, m.visits.points.size())) return refuse(bad->message);
  // Rule 4: every leg re-checked here, in this process's own world.
  const auto nodes = planning::tour_nodes(m);
  std::map<std::pair<std::size_t, std::size_t>, planning::PlanResult> legs;
  std::set<std::string> members;
  for (const auto& leg : r.legs()) {
    planning::PlanResult p = dds::plan_result_from_msg(leg.result());
    p.energy_ignored = args.energy_ignored;
    const auto from = leg.from_node(), to = leg.to_node();
    const mission::Mission leg_mission = planning::leg_mission(m, nodes[from], nodes[to]);
    if (const auto landed = planning::recheck_landed(leg_mission, p); !landed.disagreement.empty()) {
      // What fails, and where: the checks this process's own flight of the leg fails.
      std::string why = landed.disagreement;
      if (landed.scored_as_sent)
        for (const auto& problem : flyability_problems(leg_mission, p.path, p.cost)) why += "; " + problem;
      return refuse("leg " + planning::node_name(m, from) + " -> " + planning::node_name(m, to) + " from '" +
                    str(leg.result().member_id()) + "': " + why);
    }
    members.insert(str(leg.result().member_id()));
    legs[{from, to}] = std::move(p);
  }
  std::optional<planning::MissionPlan> plan;
  try {  // the order and the sorties, as in one process, on the legs as checked
    plan = planning::plan_legs(m, {args.energy_ignored}, [&](const std::vector<planning::LegRequest>& asked) {
      std::vector<planning::PlanResult> out;
      for (const auto& leg : asked) {
        const auto it = legs.find({leg.from, leg.to});
        if (it == legs.end()) throw MissingLeg("it lacks leg " + leg.name + ", which the order asks for");
        out.push_back(it->second);
      }
      return out;
    });
  } catch (const MissingLeg& e) {
    return refuse(e.what());
  }
  std::vector<std::uint32_t> order(plan->order.visits.begin(), plan->order.visits.end());
  if (order != std::vector<std::uint32_t>(r.order().begin(), r.order().end()))
    return refuse("its order is not the one its legs make");
  std::string names;
  for (const auto& name : members) names += (names.empty() ? "" : ", ") + io::printable(name);
  planned_by = "the planner pool over DDS (domain " + std::to_string(args.node.domain) + ", world v" +
               std::to_string(world.version) + "): one mission request, " + std::to_string(r.legs().size()) +
               " legs planned by " + names +
               (r.legs_sent_again() > 0 ? ", " + std::to_string(r.legs_sent_again()) + " sent again" : "");
  if (!args.json) std::printf("served by   %s\n", planned_by.c_str());
  return plan;
}

}  // namespace uavplan::cli
