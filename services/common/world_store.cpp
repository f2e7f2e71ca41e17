#include "world_store.hpp"

#include <openssl/evp.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <array>
#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

namespace uavplan::dds {

std::uint64_t world_version(const msg::WorldData& world) {
  std::vector<char> bytes(msg::WorldData::getCdrSerializedSize(world) + 8);
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  world.serialize(cdr);
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  if (EVP_Digest(bytes.data(), cdr.getSerializedDataLength(), digest.data(), &size, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 failed");
  std::uint64_t version = 0;
  std::memcpy(&version, digest.data(), sizeof version);
  return version == 0 ? 1 : version;
}

std::string world_difference(const msg::WorldData& served, const msg::WorldData& copy) {
  std::map<std::string, const msg::Obstacle*> in_copy;
  for (const auto& o : copy.obstacles()) in_copy[o.id().to_string()] = &o;
  std::vector<std::string> only_served, moved;
  for (const auto& o : served.obstacles()) {
    const auto it = in_copy.find(o.id().to_string());
    if (it == in_copy.end())
      only_served.push_back(o.id().to_string());
    else if (!(*it->second == o))
      moved.push_back(o.id().to_string());
    if (it != in_copy.end()) in_copy.erase(it);
  }
  const auto some = [](const std::vector<std::string>& ids) {
    std::string s;
    for (std::size_t i = 0; i < ids.size() && i < 3; ++i) s += (i ? ", '" : "'") + ids[i] + "'";
    return ids.size() > 3 ? s + " and " + std::to_string(ids.size() - 3) + " more" : s;
  };
  std::vector<std::string> parts;
  parts.push_back(std::to_string(served.obstacles().size()) + " obstacles served, " +
                  std::to_string(copy.obstacles().size()) + " in the copy");
  if (!only_served.empty()) parts.push_back("only served: " + some(only_served));
  if (!in_copy.empty()) {
    std::vector<std::string> ids;
    for (const auto& [id, o] : in_copy) ids.push_back(id);
    parts.push_back("only in the copy: " + some(ids));
  }
  if (!moved.empty()) parts.push_back("changed: " + some(moved));
  msg::WorldData a = served, b = copy;
  a.obstacles().clear();
  b.obstacles().clear();
  if (!(a.terrain() == b.terrain())) parts.push_back("the terrain differs");
  if (!(a.prisms() == b.prisms()))
    parts.push_back(std::to_string(served.prisms().size()) + " buildings and no-fly zones served, " +
                    std::to_string(copy.prisms().size()) + " in the copy, not the same");
  a.prisms().clear();
  b.prisms().clear();
  a.terrain(msg::TerrainData{});
  b.terrain(msg::TerrainData{});
  if (!(a == b)) parts.push_back("the area differs");
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

void WorldStore::put(const msg::WorldSnapshot& snapshot) {
  worlds_.remove_if([&](const auto& w) { return w->version() == snapshot.version(); });
  worlds_.push_front(std::make_shared<const msg::WorldSnapshot>(snapshot));
  if (snapshot.owned()) newest_owned_ = snapshot.version();
  while (worlds_.size() > capacity_) worlds_.pop_back();
}

std::shared_ptr<const msg::WorldSnapshot> WorldStore::find(std::uint64_t version) {
  if (version == 0) version = newest_owned_;
  for (auto it = worlds_.begin(); it != worlds_.end(); ++it)
    if ((*it)->version() == version) {
      worlds_.splice(worlds_.begin(), worlds_, it);
      return worlds_.front();
    }
  return nullptr;
}

}  // namespace uavplan::dds
