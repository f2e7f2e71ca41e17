#pragma once
// island::MigrationChannel over DDS for one request: batches for islands of
// this process go straight into its mailbox; the others are published on
// uavplan/plan/migrants and arrive, through deliver(), in the receiver's.
#include <set>

#include "dds_node.hpp"
#include "uavplan.h"
#include "uavplan/island/mailbox_channel.hpp"

namespace uavplan::planner {

class DdsMigrationChannel final : public island::MigrationChannel {
 public:
  DdsMigrationChannel(std::string request_id, std::set<int> local_islands, dds::Writer<msg::MigrantBatch>& writer)
      : request_id_(std::move(request_id)), local_(std::move(local_islands)), writer_(writer) {}

  void send(island::MigrantBatch batch) override;
  std::optional<island::MigrantBatch> receive(int to_island, int epoch, std::chrono::milliseconds timeout) override {
    return inbox_.receive(to_island, epoch, timeout);
  }
  /// A batch that came over DDS for one of our islands.
  void deliver(const msg::MigrantBatch& batch);

  static msg::MigrantBatch to_msg(const std::string& request_id, const island::MigrantBatch& batch);
  static island::MigrantBatch from_msg(const msg::MigrantBatch& batch);

 private:
  std::string request_id_;
  std::set<int> local_;
  dds::Writer<msg::MigrantBatch>& writer_;
  island::MailboxChannel inbox_;
};

}  // namespace uavplan::planner
