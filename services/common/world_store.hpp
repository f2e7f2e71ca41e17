#pragma once
// Worlds by content (issue 27): a world's version is a hash of what it is, so
// the same world pushed twice is one world, a request names exactly the
// world it was planned for, and several worlds (fields) live side by side.
#include <cstdint>
#include <list>
#include <memory>
#include <optional>
#include <string>

#include "uavplan.h"

namespace uavplan::dds {

/// The version of `world`: the first 8 bytes of the SHA-256 of its CDR
/// encoding (little endian), never 0 (0 names "the world model's own").
std::uint64_t world_version(const msg::WorldData& world);

/// How `copy` differs from `served`, in a few words for a message (the
/// obstacles only one has, by id; whether area or terrain differ).
std::string world_difference(const msg::WorldData& served, const msg::WorldData& copy);

/// The worlds a service has been served, by version: at most `capacity`,
/// the least recently used given up first.
class WorldStore {
 public:
  explicit WorldStore(std::size_t capacity) : capacity_(capacity) {}

  /// Keeps `snapshot` (replacing one of the same version).
  void put(const msg::WorldSnapshot& snapshot);
  /// The world of `version`; 0: the newest the world model owns. Counts as
  /// a use. nullptr when not here.
  std::shared_ptr<const msg::WorldSnapshot> find(std::uint64_t version);
  [[nodiscard]] bool empty() const { return worlds_.empty(); }
  [[nodiscard]] std::size_t size() const { return worlds_.size(); }

 private:
  std::size_t capacity_;
  std::list<std::shared_ptr<const msg::WorldSnapshot>> worlds_;  ///< most recently used first
  std::uint64_t newest_owned_ = 0;
};

}  // namespace uavplan::dds
