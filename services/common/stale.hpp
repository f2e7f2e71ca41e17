#pragma once
// Command topics are TRANSIENT_LOCAL so that nothing written just after
// matching is lost; the price is that a service joining later is replayed
// the writers' history. A command written before this process started, or
// whose deadline has passed, is history, not a command.
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <string>

#include "service_main.hpp"

namespace uavplan::dds {

inline std::uint64_t source_ms(const fdds::SampleInfo& info) {
  return static_cast<std::uint64_t>(info.source_timestamp.seconds()) * 1000 + info.source_timestamp.nanosec() / 1000000;
}

/// Who sent a sample: its writer's DDS participant (the GUID prefix, as hex).
/// Every request of one client process has the same, whatever ids it puts
/// in the sample: the estimator's per-client quota counts by it.
inline std::string sender_identity(const fdds::SampleInfo& info) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id;
  for (const auto octet : info.sample_identity.writer_guid().guidPrefix.value) {
    id += kHex[(octet >> 4) & 0xf];
    id += kHex[octet & 0xf];
  }
  return id;
}

class StaleFilter {
 public:
  StaleFilter() : started_ms_(now_ms()) {}
  /// True for a sample written before this process started.
  [[nodiscard]] bool before_start(const fdds::SampleInfo& info) const { return source_ms(info) + 50 < started_ms_; }
  /// True when `deadline_s` after it was written has passed.
  [[nodiscard]] static bool expired(const fdds::SampleInfo& info, double deadline_s) {
    return static_cast<double>(source_ms(info)) + deadline_s * 1000 < static_cast<double>(now_ms());
  }

 private:
  std::uint64_t started_ms_;
};

}  // namespace uavplan::dds
