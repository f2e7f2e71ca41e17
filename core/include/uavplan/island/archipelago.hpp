#pragma once
// Islands on threads in one process, joined by a mailbox ring.
#include "uavplan/island/island.hpp"

namespace uavplan::island {

struct ArchipelagoResult {
  optim::Candidate best;
  int best_island = 0;
  std::vector<double> convergence;  ///< best over all islands after each iteration
  std::size_t evaluations = 0;
  optim::StopReason stop = optim::StopReason::completed;
  std::vector<IslandResult> islands;
};

/// Runs `islands` islands (one thread each) to the end. Progress is called
/// with (iteration, archipelago best) as the slowest island advances.
ArchipelagoResult run_archipelago(int islands, const optim::Algorithm& algorithm, const optim::Problem& problem,
                                  const optim::SwarmSettings& settings, const MigrationPolicy& policy,
                                  const optim::Termination& termination, const optim::ProgressFn& progress = {});

/// Combines island results: best overall, per-iteration best over islands.
ArchipelagoResult combine_islands(std::vector<IslandResult> islands);

}  // namespace uavplan::island
