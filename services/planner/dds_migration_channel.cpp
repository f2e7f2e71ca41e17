#include "dds_migration_channel.hpp"

namespace uavplan::planner {

msg::MigrantBatch DdsMigrationChannel::to_msg(const std::string& request_id, const island::MigrantBatch& b) {
  msg::MigrantBatch m;
  m.request_id(request_id);
  m.epoch(static_cast<uint32_t>(b.epoch));
  m.from_island(static_cast<uint32_t>(b.from_island));
  m.to_island(static_cast<uint32_t>(b.to_island));
  for (const auto& c : b.migrants) {
    msg::Migrant migrant;
    migrant.x(c.x);
    migrant.cost(c.cost);
    m.migrants().push_back(std::move(migrant));
  }
  return m;
}

island::MigrantBatch DdsMigrationChannel::from_msg(const msg::MigrantBatch& m) {
  island::MigrantBatch b;
  b.epoch = static_cast<int>(m.epoch());
  b.from_island = static_cast<int>(m.from_island());
  b.to_island = static_cast<int>(m.to_island());
  for (const auto& migrant : m.migrants()) b.migrants.push_back({migrant.x(), migrant.cost()});
  return b;
}

void DdsMigrationChannel::send(island::MigrantBatch batch) {
  if (local_.count(batch.to_island)) {
    inbox_.send(std::move(batch));
    return;
  }
  writer_.write(to_msg(request_id_, batch));
}

void DdsMigrationChannel::deliver(const msg::MigrantBatch& batch) {
  if (local_.count(static_cast<int>(batch.to_island()))) inbox_.send(from_msg(batch));
}

}  // namespace uavplan::planner
