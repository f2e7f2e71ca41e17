#pragma once
// Running one swarm to the end: the single-island case.
#include <functional>
#include <vector>

#include "uavplan/optim/algorithm.hpp"
#include "uavplan/optim/termination.hpp"

namespace uavplan::optim {

struct RunResult {
  Candidate best;
  std::vector<double> convergence;  ///< global best after each iteration
  std::size_t evaluations = 0;
  std::size_t seed_evaluations = 0;  ///< of them, the seeds' (SwarmSettings::seeds)
  int iterations_done = 0;
  StopReason stop = StopReason::completed;
};

/// Called after each iteration with (iteration, best cost).
using ProgressFn = std::function<void(int, double)>;
/// Called after each iteration t, before it is recorded: where an island migrates.
using IterationHook = std::function<void(int t, Swarm& swarm)>;

/// Checks `termination`, iterates, calls `hook`, records the best, reports
/// progress: `settings.iterations` times, or until stopped.
RunResult run_swarm(const Algorithm& algorithm, const Problem& problem, const SwarmSettings& settings,
                    const Termination& termination, const ProgressFn& progress = {}, const IterationHook& hook = {});

}  // namespace uavplan::optim
