#include "uavplan/optim/run.hpp"

#include <algorithm>

namespace uavplan::optim {

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::completed:
      return "completed";
    case StopReason::canceled:
      return "canceled";
    case StopReason::deadline:
      return "deadline";
  }
  return "unknown";
}

StopReason stop_reason_from_string(const std::string& text) {
  for (const StopReason r : {StopReason::canceled, StopReason::deadline})
    if (text == to_string(r)) return r;
  return StopReason::completed;
}

RunResult run_swarm(const Algorithm& algorithm, const Problem& problem, const SwarmSettings& settings,
                    const Termination& termination, const ProgressFn& progress, const IterationHook& hook) {
  RunResult result;
  const auto swarm = algorithm.make_swarm(problem, settings);
  if (!settings.seeds.empty()) {
    std::vector<Candidate> seeds;
    for (const auto& x : settings.seeds)
      if (x.size() == problem.dimension()) seeds.push_back({x, problem.evaluate(x.data())});
    seeds.resize(std::min(seeds.size(), settings.particles - 1));  // the swarm keeps one of its own at least
    swarm->replace_worst(seeds);
    result.seed_evaluations = seeds.size();
  }
  result.convergence.reserve(static_cast<std::size_t>(settings.iterations));
  for (int t = 1; t <= settings.iterations; ++t) {
    if ((result.stop = termination.check()) != StopReason::completed) break;
    swarm->iterate();
    if (hook) hook(t, *swarm);
    result.convergence.push_back(swarm->best().cost);
    result.iterations_done = t;
    if (progress) progress(t, swarm->best().cost);
  }
  result.best = swarm->best();
  result.evaluations = swarm->evaluations() + result.seed_evaluations;
  return result;
}

}  // namespace uavplan::optim
