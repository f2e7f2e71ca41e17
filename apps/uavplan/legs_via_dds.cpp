// The legs of a mission planned through the planner pool (issue 30): the
// legs of a batch go out at once, each as a request of one leg, as many in
// flight as the pool's islands hold; the estimator spreads them over its
// planners like any requests. A leg that comes back without all its
// islands (a planner lost mid-leg), or NO_PLANNERS, TIMEOUT or BUSY, is sent
// again; every leg's path is re-checked here (rule 4) before the order, the
// sorties and the files rest on it.
#include "legs_via_dds.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <thread>

#include "convert.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/planning/landing_check.hpp"

namespace uavplan::cli {

namespace {

/// Codes after which a leg is worth sending again: nothing about the leg
/// itself was wrong, the pool was (a planner lost, the queue full).
bool worth_again(const msg::PlanResult& r) {
  return r.code() == msg::NO_PLANNERS || r.code() == msg::TIMEOUT || r.code() == msg::BUSY ||
         (r.code() == msg::NONE && str(r.stop_reason()) == "partial");
}

int exit_code_of_leg(msg::ErrorCode code) {
  switch (code) {
    case msg::NO_VALID_PATH:
      return kNoFeasiblePath;
    case msg::CANCELED:
      return kCanceled;
    case msg::NO_PLANNERS:
    case msg::NO_WORLD:
    case msg::TIMEOUT:
    case msg::BUSY:
      return kSystemError;
    default:
      return kBadInput;
  }
}

// The legs in flight, for the progress line: leg -> (iteration, iterations).
class LegBoard {
 public:
  explicit LegBoard(bool tty) : tty_(tty) {}
  void running(std::size_t leg, int t, int of) {
    std::lock_guard lock(mutex_);
    at_[leg] = {t, of};
    draw();
  }
  void done(std::size_t leg, const std::string& line) {
    std::lock_guard lock(mutex_);
    at_.erase(leg);
    ++done_;
    if (tty_) std::fprintf(stderr, "\r%78s\r", "");
    std::fprintf(stderr, "%s\n", line.c_str());
    draw();
  }
  void clear() const {
    if (tty_) std::fprintf(stderr, "\r%78s\r", "");
  }

 private:
  void draw() const {
    if (!tty_) return;
    std::string line = "legs: " + std::to_string(done_) + " planned";
    for (const auto& [leg, it] : at_)
      line += ", leg " + std::to_string(leg + 1) + " " + std::to_string(it.first) + "/" + std::to_string(it.second);
    std::fprintf(stderr, "\r%-78.78s", line.c_str());
  }
  bool tty_;
  std::mutex mutex_;
  std::map<std::size_t, std::pair<int, int>> at_;
  std::size_t done_ = 0;
};

}  // namespace

std::size_t legs_in_flight(dds::PoolClient& client, int leg_islands) {
  int pool = 0;
  for (const auto& p : client.view(std::chrono::milliseconds(600)).planners) pool += static_cast<int>(p.islands());
  if (pool <= 0 || leg_islands <= 0) return 1;
  return static_cast<std::size_t>(std::max(1, pool / std::min(pool, leg_islands)));
}

planning::LegBatchFn legs_via_dds(dds::PoolClient& client, const PlanArgs& args, LegFanout& fanout) {
  return [&client, &args, &fanout](const std::vector<planning::LegRequest>& legs) {
    std::vector<planning::PlanResult> results(legs.size());
    std::vector<std::string> failures(legs.size());
    std::vector<int> codes(legs.size(), kSuccess);
    LegBoard board(isatty(fileno(stderr)) != 0 && !args.json);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};  // a leg got no plan: the mission has none, send no more
    const auto work = [&] {
      for (std::size_t k; !failed.load() && !g_cancel.load() && (k = next.fetch_add(1)) < legs.size();) {
        const auto& leg = legs[k];
        msg::PlanResult r;
        int attempt = 0;
        for (; attempt < kLegAttempts; ++attempt) {
          r = client
                  .plan(
                      leg.mission, {args.energy_ignored, false, args.max_queue_s},
                      [&](int t, int of, double) { board.running(leg.index, t, of); }, g_cancel)
                  .result;
          // The last attempt's partial answer is a plan all the same.
          if (!worth_again(r) || (attempt + 1 == kLegAttempts && r.code() == msg::NONE)) break;
          std::lock_guard lock(fanout.mutex);
          ++fanout.sent_again;
        }
        const std::string name = "leg " + std::to_string(leg.index + 1) + " (" + leg.name + ")";
        if (r.code() != msg::NONE && r.code() != msg::NO_VALID_PATH) {
          codes[k] = exit_code_of_leg(r.code());
          failures[k] = name + ": " + dds::to_string(r.code()) + ": " + io::printable(str(r.message()));
          failed.store(true);
          continue;
        }
        if (r.waypoints().empty()) {
          codes[k] = kNoFeasiblePath;
          failures[k] = name + ": " + io::printable(str(r.message()));
          failed.store(true);
          continue;
        }
        planning::PlanResult p = dds::plan_result_from_msg(r);
        p.energy_ignored = args.energy_ignored;
        if (const auto landed = planning::recheck_landed(leg.mission, p); !landed.disagreement.empty()) {
          codes[k] = kSystemError;
          failures[k] = name + " from '" + io::printable(str(r.member_id())) +
                        "' does not hold against this mission: " + landed.disagreement;
          failed.store(true);
          continue;
        }
        char line[240];
        std::snprintf(line, sizeof line, "uavplan: %s: J %.3f by %s island %u%s%s", name.c_str(), p.cost.J_total,
                      io::printable(str(r.member_id())).c_str(), r.island(),
                      attempt > 0 ? (", sent " + std::to_string(attempt + 1) + " times").c_str() : "",
                      str(r.stop_reason()) == "partial" ? ", partial" : "");
        board.done(leg.index, line);
        {
          std::lock_guard lock(fanout.mutex);
          fanout.members.insert(str(r.member_id()));
        }
        results[k] = std::move(p);
      }
    };
    const std::size_t threads = std::min(legs.size(), std::max<std::size_t>(1, fanout.in_flight));
    std::vector<std::thread> pool;
    for (std::size_t i = 0; i < threads; ++i) pool.emplace_back(work);
    for (auto& t : pool) t.join();
    board.clear();
    if (g_cancel.load()) throw LegFailure(kCanceled, "canceled: the legs in flight were canceled, no file written");
    for (std::size_t k = 0; k < legs.size(); ++k)
      if (codes[k] != kSuccess) throw LegFailure(codes[k], failures[k]);
    return results;
  };
}

}  // namespace uavplan::cli
