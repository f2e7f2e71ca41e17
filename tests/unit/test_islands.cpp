// The island model of optimizers.md: migration, the ring, reproducibility.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <set>

#include "test_functions.hpp"
#include "uavplan/island/archipelago.hpp"
#include "uavplan/island/mailbox_channel.hpp"
#include "uavplan/optim/registry.hpp"

using namespace uavplan;

namespace {
optim::SwarmSettings settings(std::uint64_t seed, int iterations = 40) {
  optim::SwarmSettings s;
  s.particles = 20;
  s.iterations = iterations;
  s.seed = seed;
  return s;
}

// A mailbox that records how an island asks for migrants: the epochs in
// which it was willing to wait (a timeout above 0), and every call.
// `on_receive` (optional) runs before each receive, with the call count.
class RecordingChannel final : public island::MigrationChannel {
 public:
  void send(island::MigrantBatch batch) override { mailbox_.send(std::move(batch)); }
  std::optional<island::MigrantBatch> receive(int to_island, int epoch, std::chrono::milliseconds timeout) override {
    ++calls;
    if (timeout > std::chrono::milliseconds(0)) waited_epochs.insert(epoch);
    if (on_receive) on_receive(calls);
    return mailbox_.receive(to_island, epoch, timeout);
  }

  int calls = 0;
  std::set<int> waited_epochs;
  std::function<void(int)> on_receive;

 private:
  island::MailboxChannel mailbox_;
};

double ms_since(std::chrono::steady_clock::time_point began) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count();
}
}  // namespace

TEST(Migration, MovesTheBestParticlesIntoTheWorstPlaces) {
  for (const auto& name : optim::algorithm_names()) {
    const test::Sphere p(4);
    const auto algorithm = optim::find_algorithm(name);
    const auto good = algorithm->make_swarm(p, settings(1));
    for (int i = 0; i < 30; ++i) good->iterate();
    const auto bad = algorithm->make_swarm(p, settings(2));
    const auto migrants = good->best_members(2);
    ASSERT_EQ(migrants.size(), 2u);
    EXPECT_LE(migrants[0].cost, migrants[1].cost);
    EXPECT_EQ(migrants[0].cost, good->best().cost);

    bad->replace_worst(migrants);
    EXPECT_EQ(bad->best().cost, migrants[0].cost) << name;
    const auto top = bad->best_members(2);
    EXPECT_EQ(top[0].x, migrants[0].x) << name;  // positions carried exactly (theta-PSO included)
    EXPECT_NEAR(top[1].cost, migrants[1].cost, 0) << name;
  }
}

TEST(Ring, SuccessorAndPredecessorWrapAround) {
  const island::RingTopology ring{4};
  EXPECT_EQ(ring.successor(3), 0);
  EXPECT_EQ(ring.predecessor(0), 3);
  EXPECT_EQ(ring.successor(1), 2);
}

TEST(Mailbox, DeliversByIslandAndEpochAndTimesOut) {
  island::MailboxChannel channel;
  channel.send({0, 1, 2, {{{1.0}, 3.0}}});
  EXPECT_FALSE(channel.receive(1, 1, std::chrono::milliseconds(1)).has_value());
  EXPECT_FALSE(channel.receive(0, 2, std::chrono::milliseconds(1)).has_value());
  const auto got = channel.receive(1, 2, std::chrono::milliseconds(1));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->migrants.at(0).cost, 3.0);
}

TEST(Archipelago, SameSeedIsReproducibleAndEveryEpochGetsItsMigrants) {
  const test::Rastrigin p(6);
  const auto algorithm = optim::find_algorithm("gepso");
  const island::MigrationPolicy policy{10, 2, std::chrono::seconds(30)};
  const auto a = island::run_archipelago(4, *algorithm, p, settings(5), policy, {});
  const auto b = island::run_archipelago(4, *algorithm, p, settings(5), policy, {});
  EXPECT_EQ(a.best.x, b.best.x);
  EXPECT_EQ(a.convergence, b.convergence);
  ASSERT_EQ(a.islands.size(), 4u);
  for (const auto& i : a.islands) {
    EXPECT_EQ(i.stats.epochs, 3);  // after iterations 10, 20, 30 (not after the last)
    EXPECT_EQ(i.stats.batches_missed, 0);
  }
  EXPECT_EQ(a.evaluations, 4u * (20 + 40 * 20));
}

TEST(Archipelago, IslandsUseSeedPlusIndex) {
  const test::Rastrigin p(6);
  const auto algorithm = optim::find_algorithm("pso");
  const island::MigrationPolicy no_migration{10, 0, std::chrono::milliseconds(0)};
  const auto run = island::run_archipelago(2, *algorithm, p, settings(5), no_migration, {});
  const auto alone = optim::run_swarm(*algorithm, p, settings(6), {});
  EXPECT_EQ(run.islands[1].run.best.x, alone.best.x);
}

TEST(Island, GoesOnWithoutMigrantsFromADeadPeerAndWaitsForItOnlyOnce) {
  // Island 1 of a ring of 2 whose island 0 never runs: every epoch misses,
  // but only the first one waits the timeout: the later ones only look.
  const test::Sphere p(3);
  RecordingChannel channel;
  const auto r = island::run_island(1, {2}, *optim::find_algorithm("gepso"), p, settings(1, 100),
                                    {10, 2, std::chrono::milliseconds(300)}, channel, {});
  EXPECT_EQ(r.run.iterations_done, 100);
  EXPECT_EQ(r.stats.batches_missed, 9);
  EXPECT_EQ(channel.waited_epochs, std::set<int>{1});  // not all 9
  std::printf("waited %.0f ms for a dead peer over 9 epochs (timeout 300 ms)\n",
              std::chrono::duration<double, std::milli>(r.stats.wait_time).count());
}

TEST(Island, CancelWhileWaitingForMigrantsIsSeenPromptly) {
  // The cancel comes while the island waits (10 s) for the first epoch's
  // migrants, which never come: it must ask no more after that.
  const test::Sphere p(3);
  RecordingChannel channel;
  const optim::Termination t;
  int canceled_at = 0;
  channel.on_receive = [&](int call) {
    if (call != 3) return;
    t.cancel();
    canceled_at = call;
  };
  const auto began = std::chrono::steady_clock::now();
  const auto r = island::run_island(1, {2}, *optim::find_algorithm("gepso"), p, settings(1, 1000),
                                    {1, 2, std::chrono::seconds(10)}, channel, t);
  EXPECT_EQ(r.run.stop, optim::StopReason::canceled);
  EXPECT_EQ(canceled_at, 3);
  EXPECT_EQ(channel.calls, canceled_at);  // the wait ends with the receive the cancel came in, not the 10 s timeout
  EXPECT_EQ(r.run.iterations_done, 1);
  std::printf("canceled after %.0f ms (migrant timeout 10 s)\n", ms_since(began));
}
