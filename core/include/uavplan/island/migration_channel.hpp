#pragma once
// How migrants travel between islands (pagmo's topology + transport). The
// island model only sees this interface: in one process it is a mailbox, in
// the planner pool it is a DDS topic.
#include <chrono>
#include <optional>
#include <vector>

#include "uavplan/optim/problem.hpp"

namespace uavplan::island {

struct MigrantBatch {
  int from_island = 0;
  int to_island = 0;
  int epoch = 0;
  std::vector<optim::Candidate> migrants;
};

class MigrationChannel {
 public:
  virtual ~MigrationChannel() = default;
  virtual void send(MigrantBatch batch) = 0;
  /// The batch for island `to_island` of epoch `epoch`, waiting at most
  /// `timeout`; nullopt when it did not come (dead or slow peer).
  virtual std::optional<MigrantBatch> receive(int to_island, int epoch, std::chrono::milliseconds timeout) = 0;
};

}  // namespace uavplan::island
