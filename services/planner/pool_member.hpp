#pragma once
// uavplan-planner: one member of the planner pool. It heartbeats its islands
// and algorithms, runs its share of the islands of every request it is
// assigned, migrates over DDS, reports best-so-far, and sends each island's
// final best to the energy estimator.
#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>

#include "dds_migration_channel.hpp"
#include "island_workers.hpp"
#include "recent_ids.hpp"
#include "stale.hpp"
#include "topics.hpp"
#include "uavplan.h"
#include "uavplan/optim/termination.hpp"
#include "uavplanPubSubTypes.h"

namespace uavplan::planner {

struct MemberOptions {
  dds::NodeOptions node;
  int islands = 2;
};

class PoolMember {
 public:
  explicit PoolMember(const MemberOptions& options);
  ~PoolMember();
  /// Heartbeats until a stop is requested; then cancels and waits for its islands.
  void run();

 private:
  struct Job;
  void on_assignment(const msg::PlanAssignment& assignment, const dds::fdds::SampleInfo& info);
  void on_cancel(const msg::CancelRequest& cancel);
  void on_migrants(const msg::MigrantBatch& batch);
  void start_job(const msg::PlanAssignment& assignment, const msg::PoolMember& me);
  void remember(const std::string& id, double deadline_s);  // mutex held
  void run_island(const std::shared_ptr<Job>& job, int island);
  void finish_island(const std::shared_ptr<Job>& job);

  MemberOptions options_;
  dds::StaleFilter stale_;
  std::mutex mutex_;
  std::condition_variable idle_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;  // by job id (the estimator's)
  /// Migrants for jobs not started yet; at most this many batches in all
  /// (a batch may be large: a flood of ids must not grow the process).
  static constexpr std::size_t kMaxEarlyMigrantBatches = 256;
  std::map<std::string, std::vector<msg::MigrantBatch>> early_migrants_;
  std::size_t early_migrants_count_ = 0;
  /// Jobs already taken (and canceled requests), until a replay of their
  /// assignment would be stale anyway.
  dds::RecentIds seen_{65536};
  int running_islands_ = 0;
  dds::Node node_;
  dds::Writer<msg::PlannerStatus> status_;
  dds::Writer<msg::MigrantBatch> migrants_;
  dds::Writer<msg::IslandFeedback> feedback_;
  dds::Writer<msg::IslandCandidate> candidates_;
  IslandWorkers workers_;  // last: its threads use everything above
};

}  // namespace uavplan::planner
