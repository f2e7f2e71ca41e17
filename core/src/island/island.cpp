#include "uavplan/island/island.hpp"

#include <algorithm>

namespace uavplan::island {

namespace {

// Waits for this epoch's migrants in short slices, so that a cancel or the
// deadline is seen while waiting too.
std::optional<MigrantBatch> await_migrants(MigrationChannel& channel, int index, int epoch,
                                           std::chrono::milliseconds timeout, const optim::Termination& termination) {
  using Clock = std::chrono::steady_clock;
  const auto give_up = Clock::now() + timeout;
  constexpr std::chrono::milliseconds slice{20};
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(give_up - Clock::now());
    auto got = channel.receive(index, epoch, std::clamp(left, std::chrono::milliseconds{0}, slice));
    if (got || left <= slice || termination.check() != optim::StopReason::completed) return got;
  }
}

}  // namespace

IslandResult run_island(int index, const RingTopology& topology, const optim::Algorithm& algorithm,
                        const optim::Problem& problem, optim::SwarmSettings settings, const MigrationPolicy& policy,
                        MigrationChannel& channel, const optim::Termination& termination,
                        const optim::ProgressFn& on_iteration) {
  IslandResult out;
  out.index = index;
  settings.seed += static_cast<std::uint64_t>(index);  // each island its own seed
  const bool migrating = topology.size > 1 && policy.migrants > 0 && policy.interval > 0;
  const int last = settings.iterations;
  bool predecessor_silent = false;
  const auto migrate = [&](int t, optim::Swarm& swarm) {
    if (!migrating || t % policy.interval != 0 || t >= last) return;
    const int epoch = t / policy.interval;
    channel.send(
        {index, topology.successor(index), epoch, swarm.best_members(static_cast<std::size_t>(policy.migrants))});
    const auto waited_from = std::chrono::steady_clock::now();
    // A predecessor that missed an epoch is presumed dead: later epochs only
    // look for its migrants without waiting, until one arrives again. A dead
    // peer then costs one timeout, not one per epoch.
    const auto timeout = predecessor_silent ? std::chrono::milliseconds(0) : policy.timeout;
    const auto batch = await_migrants(channel, index, epoch, timeout, termination);
    predecessor_silent = !batch;
    out.stats.wait_time += std::chrono::steady_clock::now() - waited_from;
    ++out.stats.epochs;
    if (batch)
      swarm.replace_worst(batch->migrants);
    else
      ++out.stats.batches_missed;
  };
  out.run = optim::run_swarm(algorithm, problem, settings, termination, on_iteration, migrate);
  return out;
}

}  // namespace uavplan::island
