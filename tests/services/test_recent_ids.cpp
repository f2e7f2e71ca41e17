#include <gtest/gtest.h>

#include <string>

#include "recent_ids.hpp"

namespace uavplan::dds {
namespace {

using Clock = RecentIds::Clock;

TEST(RecentIds, RemembersUntilExpiry) {
  RecentIds ids(8);
  const auto now = Clock::now();
  ids.remember("request-with-an-id-longer-than-any-short-string-buffer", now + std::chrono::seconds(5));
  ids.remember("b", now + std::chrono::seconds(1));
  EXPECT_TRUE(ids.contains("request-with-an-id-longer-than-any-short-string-buffer"));
  EXPECT_TRUE(ids.contains("b"));
  EXPECT_FALSE(ids.contains("c"));
  ids.forget_expired(now + std::chrono::seconds(2));
  EXPECT_FALSE(ids.contains("b"));
  EXPECT_TRUE(ids.contains("request-with-an-id-longer-than-any-short-string-buffer"));
}

TEST(RecentIds, KeepsTheLaterExpiryOfAnIdSeenTwice) {
  RecentIds ids(8);
  const auto now = Clock::now();
  ids.remember("a", now + std::chrono::seconds(5));
  ids.remember("a", now + std::chrono::seconds(1));  // a cancel after the run: the run's entry stands
  ids.forget_expired(now + std::chrono::seconds(2));
  EXPECT_TRUE(ids.contains("a"));
  EXPECT_EQ(ids.size(), 1u);
}

TEST(RecentIds, AFloodOfIdsStaysWithinTheCapacity) {
  RecentIds ids(100);
  const auto later = Clock::now() + std::chrono::hours(1);
  for (int i = 0; i < 10000; ++i) ids.remember("flood-" + std::to_string(i), later + std::chrono::seconds(i));
  EXPECT_EQ(ids.size(), 100u);
  EXPECT_TRUE(ids.contains("flood-9999"));  // the newest stay, the soonest to expire went
  EXPECT_FALSE(ids.contains("flood-0"));
}

}  // namespace
}  // namespace uavplan::dds
