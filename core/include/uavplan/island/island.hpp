#pragma once
// One island: a swarm with its own seed (seed + index) that migrates over a
// channel every `interval` iterations, epoch-synchronously (optimizers.md).
#include <functional>

#include "uavplan/island/migration_channel.hpp"
#include "uavplan/island/ring_topology.hpp"
#include "uavplan/optim/run.hpp"

namespace uavplan::island {

struct MigrationPolicy {
  int interval = 10;
  int migrants = 2;
  std::chrono::milliseconds timeout{200};
};

struct IslandStats {
  int epochs = 0;
  int batches_missed = 0;                 ///< epochs that went on without migrants (timeout)
  std::chrono::nanoseconds wait_time{0};  ///< total time spent waiting for migrants
};

struct IslandResult {
  int index = 0;
  optim::RunResult run;
  IslandStats stats;
};

/// Runs island `index` of `topology` to the end. After a missed epoch the
/// island stops waiting for its predecessor (it polls) until a batch from it
/// arrives again. `on_iteration` (optional)
/// is called after each iteration with (iteration, island best cost).
IslandResult run_island(int index, const RingTopology& topology, const optim::Algorithm& algorithm,
                        const optim::Problem& problem, optim::SwarmSettings settings, const MigrationPolicy& policy,
                        MigrationChannel& channel, const optim::Termination& termination,
                        const optim::ProgressFn& on_iteration = {});

}  // namespace uavplan::island
