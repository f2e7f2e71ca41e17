// The estimator's waiting room (services/energy_estimator/admission_queue.hpp):
// bounded in all and per client, and fair: clients take turns, so that one
// client's flood cannot starve another (issue 27).
#include <gtest/gtest.h>

#include "admission_queue.hpp"

using uavplan::estimator::AdmissionQueue;
using uavplan::estimator::QueueLimits;

namespace {

const auto kNow = AdmissionQueue::Clock::now();

AdmissionQueue::Entry entry(const std::string& id, const std::string& client, bool ready = true) {
  return {id, client, kNow, kNow + std::chrono::seconds(10), ready};
}

std::string pop_id(AdmissionQueue& q) {
  const auto e = q.pop([](const AdmissionQueue::Entry&) { return true; });
  return e ? e->id : "";
}

}  // namespace

TEST(AdmissionQueue, ClientsTakeTurnsSoAFloodDoesNotStarveAnother) {
  AdmissionQueue q({100, 100, std::chrono::seconds(30)});
  for (int i = 0; i < 5; ++i)
    ASSERT_EQ(q.push(entry("flood-" + std::to_string(i), "flooder")), AdmissionQueue::Verdict::queued);
  ASSERT_EQ(q.push(entry("normal", "normal-client")), AdmissionQueue::Verdict::queued);
  EXPECT_EQ(q.position("normal"), 2u);  // behind one of the flood, not five
  EXPECT_EQ(pop_id(q), "flood-0");
  EXPECT_EQ(pop_id(q), "normal");
  EXPECT_EQ(pop_id(q), "flood-1");
  EXPECT_EQ(q.size(), 3u);
}

TEST(AdmissionQueue, ThePositionIsThePopOrder) {
  AdmissionQueue q({100, 100, std::chrono::seconds(30)});
  for (const auto* c : {"a", "b", "c"})
    for (int i = 0; i < 3; ++i) q.push(entry(std::string(c) + std::to_string(i), c));
  std::vector<std::string> order;
  for (const auto* e : q.in_order()) order.push_back(e->id);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(q.position(order[i]), i + 1);
  for (const auto& id : order) EXPECT_EQ(pop_id(q), id);
  EXPECT_EQ(q.size(), 0u);
}

TEST(AdmissionQueue, BoundedInAllAndPerClient) {
  AdmissionQueue q({4, 2, std::chrono::seconds(30)});
  EXPECT_EQ(q.push(entry("a1", "a")), AdmissionQueue::Verdict::queued);
  EXPECT_EQ(q.push(entry("a2", "a")), AdmissionQueue::Verdict::queued);
  EXPECT_EQ(q.push(entry("a3", "a")), AdmissionQueue::Verdict::client_full);
  EXPECT_EQ(q.push(entry("b1", "b")), AdmissionQueue::Verdict::queued);
  EXPECT_EQ(q.push(entry("c1", "c")), AdmissionQueue::Verdict::queued);
  EXPECT_EQ(q.push(entry("d1", "d")), AdmissionQueue::Verdict::queue_full);
  EXPECT_EQ(q.size(), 4u);
  EXPECT_EQ(q.queued_by("a"), 2u);
}

TEST(AdmissionQueue, NoOvertakingWhenTheNextDoesNotFit) {
  AdmissionQueue q({100, 100, std::chrono::seconds(30)});
  q.push(entry("big", "a"));
  q.push(entry("small", "b"));
  // The pool cannot take "big" now: nothing is admitted, "small" does not pass it.
  EXPECT_FALSE(q.pop([](const AdmissionQueue::Entry& e) { return e.id != "big"; }));
  EXPECT_EQ(q.position("big"), 1u);
  EXPECT_EQ(pop_id(q), "big");
}

TEST(AdmissionQueue, WaitingForItsWorldIsPassedOverButCounted) {
  AdmissionQueue q({2, 2, std::chrono::seconds(30)});
  q.push(entry("no-world-yet", "a", false));
  q.push(entry("ready", "b"));
  EXPECT_EQ(q.push(entry("more", "c")), AdmissionQueue::Verdict::queue_full);
  EXPECT_EQ(q.position("no-world-yet"), 0u);
  EXPECT_EQ(pop_id(q), "ready");
  EXPECT_EQ(pop_id(q), "");
  q.set_ready("no-world-yet", true);
  EXPECT_EQ(pop_id(q), "no-world-yet");
}

TEST(AdmissionQueue, ARequestWaitsNoLongerThanTheBoundOrWhatItAsked) {
  AdmissionQueue q({100, 100, std::chrono::seconds(5)});
  auto asks_more = entry("asks-more", "a");
  asks_more.give_up = kNow + std::chrono::hours(1);  // more than the estimator allows: 5 s
  auto asks_less = entry("asks-less", "b");
  asks_less.give_up = kNow + std::chrono::seconds(2);
  q.push(asks_more);
  q.push(asks_less);
  EXPECT_TRUE(q.expire(kNow + std::chrono::seconds(1)).empty());
  auto gone = q.expire(kNow + std::chrono::seconds(3));
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].id, "asks-less");
  gone = q.expire(kNow + std::chrono::seconds(6));
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].id, "asks-more");
  EXPECT_EQ(q.size(), 0u);
}

TEST(AdmissionQueue, ACanceledRequestLeaves) {
  AdmissionQueue q({100, 100, std::chrono::seconds(30)});
  q.push(entry("a1", "a"));
  q.push(entry("a2", "a"));
  EXPECT_TRUE(q.remove("a1"));
  EXPECT_FALSE(q.remove("a1"));
  EXPECT_EQ(q.position("a2"), 1u);
}
