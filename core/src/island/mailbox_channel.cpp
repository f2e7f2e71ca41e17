#include "uavplan/island/mailbox_channel.hpp"

namespace uavplan::island {

void MailboxChannel::send(MigrantBatch batch) {
  {
    std::lock_guard lock(mutex_);
    const auto key = std::pair{batch.to_island, batch.epoch};
    boxes_[key] = std::move(batch);
  }
  arrived_.notify_all();
}

std::optional<MigrantBatch> MailboxChannel::receive(int to_island, int epoch, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  const auto key = std::pair{to_island, epoch};
  if (!arrived_.wait_for(lock, timeout, [&] { return boxes_.count(key) > 0; })) return std::nullopt;
  auto node = boxes_.extract(key);
  return std::move(node.mapped());
}

}  // namespace uavplan::island
