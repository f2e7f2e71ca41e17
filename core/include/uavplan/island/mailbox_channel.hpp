#pragma once
// MigrationChannel within one process: a locked mailbox per receiving island.
#include <condition_variable>
#include <map>
#include <mutex>

#include "uavplan/island/migration_channel.hpp"

namespace uavplan::island {

class MailboxChannel final : public MigrationChannel {
 public:
  void send(MigrantBatch batch) override;
  std::optional<MigrantBatch> receive(int to_island, int epoch, std::chrono::milliseconds timeout) override;

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<std::pair<int, int>, MigrantBatch> boxes_;  // (to_island, epoch)
};

}  // namespace uavplan::island
