#include "uavplan/island/archipelago.hpp"

#include <algorithm>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

#include "uavplan/island/mailbox_channel.hpp"

namespace uavplan::island {

namespace {

// Reports (iteration, best) once every island has reached that iteration.
class ProgressJoin {
 public:
  ProgressJoin(int islands, optim::ProgressFn fn)
      : fn_(std::move(fn)),
        done_(static_cast<std::size_t>(islands), 0),
        best_(static_cast<std::size_t>(islands), std::numeric_limits<double>::infinity()) {}

  void report(int island, int t, double best) {
    if (!fn_) return;
    std::lock_guard lock(mutex_);
    done_[static_cast<std::size_t>(island)] = t;
    best_[static_cast<std::size_t>(island)] = best;
    const int slowest = *std::min_element(done_.begin(), done_.end());
    if (slowest > reported_) {
      reported_ = slowest;
      fn_(slowest, *std::min_element(best_.begin(), best_.end()));
    }
  }

 private:
  optim::ProgressFn fn_;
  std::mutex mutex_;
  std::vector<int> done_;
  std::vector<double> best_;
  int reported_ = 0;
};

}  // namespace

ArchipelagoResult run_archipelago(int islands, const optim::Algorithm& algorithm, const optim::Problem& problem,
                                  const optim::SwarmSettings& settings, const MigrationPolicy& policy,
                                  const optim::Termination& termination, const optim::ProgressFn& progress) {
  MailboxChannel channel;
  const RingTopology ring{islands};
  ProgressJoin join(islands, progress);
  std::vector<IslandResult> results(static_cast<std::size_t>(islands));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(islands));
  std::vector<std::thread> threads;
  const auto start_island = [&](int i) {
    threads.emplace_back([&, i] {
      try {
        results[static_cast<std::size_t>(i)] =
            run_island(i, ring, algorithm, problem, settings, policy, channel, termination,
                       [&](int t, double best) { join.report(i, t, best); });
      } catch (...) {
        errors[static_cast<std::size_t>(i)] = std::current_exception();
        termination.cancel();  // the others should not wait for this one
      }
    });
  };
  std::string start_error;
  for (int i = 0; i < islands && start_error.empty(); ++i) {
    try {
      start_island(i);
    } catch (const std::system_error& e) {  // out of threads: stop the ones that run, then say so
      start_error = "cannot start island " + std::to_string(i) + " of " + std::to_string(islands) + ": " + e.what();
      termination.cancel();
    }
  }
  for (auto& t : threads) t.join();
  if (!start_error.empty()) throw std::runtime_error(start_error);
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  return combine_islands(std::move(results));
}

ArchipelagoResult combine_islands(std::vector<IslandResult> islands) {
  ArchipelagoResult out;
  out.best.cost = std::numeric_limits<double>::infinity();
  std::size_t longest = 0;
  for (const IslandResult& r : islands) longest = std::max(longest, r.run.convergence.size());
  out.convergence.assign(longest, std::numeric_limits<double>::infinity());
  for (const IslandResult& r : islands) {
    if (out.best.x.empty() || r.run.best.cost < out.best.cost) {
      out.best = r.run.best;
      out.best_island = r.index;
    }
    out.evaluations += r.run.evaluations;
    if (out.stop == optim::StopReason::completed) out.stop = r.run.stop;
    // An island that stopped early keeps its last best for later iterations.
    for (std::size_t t = 0; t < longest && !r.run.convergence.empty(); ++t)
      out.convergence[t] = std::min(out.convergence[t], r.run.convergence[std::min(t, r.run.convergence.size() - 1)]);
  }
  out.islands = std::move(islands);
  return out;
}

}  // namespace uavplan::island
