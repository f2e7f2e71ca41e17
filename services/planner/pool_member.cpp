#include "pool_member.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include "convert.hpp"
#include "uavplan/island/island.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/swarm_plan.hpp"
#include "validation.hpp"

namespace uavplan::planner {

namespace t = dds::topics;

// Everything one round of a request needs while its islands run here.
struct PoolMember::Job {
  std::string job_id;      // the estimator's: assignments, migrants and candidates carry it
  std::string request_id;  // the client's: feedback and cancels carry it
  std::string client_id;
  std::unique_ptr<planning::SwarmPlan> plan;
  std::unique_ptr<planning::SwarmSearch> search;  // shared by the islands: the seeds are the same for each
  std::unique_ptr<DdsMigrationChannel> channel;
  optim::Termination termination;
  int total_islands = 0;
  int islands_left = 0;
};

PoolMember::PoolMember(const MemberOptions& options)
    : options_(options),
      node_(options.node),
      status_(node_.writer<msg::PlannerStatus, msg::PlannerStatusPubSubType>(t::kPoolStatus.name, t::kPoolStatus.qos)),
      migrants_(node_.writer<msg::MigrantBatch, msg::MigrantBatchPubSubType>(t::kMigrants.name, t::kMigrants.qos)),
      feedback_(node_.writer<msg::IslandFeedback, msg::IslandFeedbackPubSubType>(t::kFeedback.name, t::kFeedback.qos)),
      candidates_(node_.writer<msg::IslandCandidate, msg::IslandCandidatePubSubType>(t::kPlanCandidate.name,
                                                                                     t::kPlanCandidate.qos)),
      // Twice the islands it offers: one request's islands may still be ending as the next one's begin.
      workers_(2 * static_cast<std::size_t>(options.islands), 4 * static_cast<std::size_t>(options.islands)) {
  node_.reader<msg::MigrantBatch, msg::MigrantBatchPubSubType>(
      t::kMigrants.name, t::kMigrants.qos, [this](const msg::MigrantBatch& b, const auto&) { on_migrants(b); });
  node_.reader<msg::CancelRequest, msg::CancelRequestPubSubType>(
      t::kPlanCancel.name, t::kPlanCancel.qos, [this](const msg::CancelRequest& c, const auto&) { on_cancel(c); });
  node_.reader<msg::PlanAssignment, msg::PlanAssignmentPubSubType>(
      t::kPlanAssignment.name, t::kPlanAssignment.qos,
      [this](const msg::PlanAssignment& a, const auto& info) { on_assignment(a, info); });
}

PoolMember::~PoolMember() = default;

void PoolMember::on_assignment(const msg::PlanAssignment& assignment, const dds::fdds::SampleInfo& info) {
  const auto& request = assignment.request();
  if (stale_.before_start(info) || dds::StaleFilter::expired(info, request.deadline_s())) return;
  for (const auto& member : assignment.members()) {
    if (str(member.member_id()) != options_.node.name) continue;
    try {
      start_job(assignment, member);
    } catch (const std::exception& e) {  // a bad sample must not stop the service
      spdlog::error("request {}: cannot start: {}", str(request.request_id()), e.what());
    }
    return;
  }
}

void PoolMember::start_job(const msg::PlanAssignment& assignment, const msg::PoolMember& me) {
  const auto& request = assignment.request();
  if (const auto bad = dds::check_assignment(assignment)) throw std::invalid_argument(bad->message);
  const int total = static_cast<int>(assignment.total_islands());
  if (total < 1 || me.first_island() + me.islands() > assignment.total_islands())
    throw std::invalid_argument("island range outside the ring");

  auto job = std::make_shared<Job>();
  job->job_id = str(assignment.request_id());
  job->request_id = str(request.request_id());
  job->client_id = str(request.client_id());
  // The plan the estimator prepared: its routes and margin, none computed here.
  std::vector<planning::ReferenceRoute> routes;
  for (const auto& r : assignment.routes()) routes.push_back(dds::route_from_msg(r));
  job->plan = std::make_unique<planning::SwarmPlan>(
      planning::swarm_plan_from(dds::mission_from_request(request, assignment.world(), total), assignment.margin_m(),
                                std::move(routes), request.energy_ignored()));
  job->search = std::make_unique<planning::SwarmSearch>(*job->plan);
  std::set<int> local;
  for (uint32_t i = 0; i < me.islands(); ++i) local.insert(static_cast<int>(me.first_island() + i));
  job->channel = std::make_unique<DdsMigrationChannel>(job->job_id, local, migrants_);
  // Islands stop a little before the request's deadline, so that their
  // candidates reach the estimator before it gives up on them.
  const double margin = std::min(0.5, 0.1 * request.deadline_s());
  job->termination = optim::Termination(optim::Termination::Clock::now() +
                                        std::chrono::duration_cast<std::chrono::nanoseconds>(
                                            std::chrono::duration<double>(request.deadline_s() - margin)));
  job->total_islands = total;
  job->islands_left = static_cast<int>(local.size());
  {
    std::lock_guard lock(mutex_);
    // History replayed, or a request canceled before its assignment came: not run.
    if (seen_.contains(job->job_id) || seen_.contains(job->request_id)) return;
    remember(job->job_id, request.deadline_s());
    jobs_[job->job_id] = job;
    running_islands_ += job->islands_left;
    // Migrants that arrived before the assignment did.
    if (auto early = early_migrants_.extract(job->job_id)) {
      early_migrants_count_ -= early.mapped().size();
      for (const auto& b : early.mapped()) job->channel->deliver(b);
    }
  }
  const auto& ps = job->plan->mission.planner;
  spdlog::info("request {}: islands {}..{} of {} ({}, {} x {}, job {})", job->request_id, me.first_island(),
               me.first_island() + me.islands() - 1, total, ps.algorithm, ps.particles, ps.iterations, job->job_id);
  for (int island : local)
    if (!workers_.submit([this, job, island] { run_island(job, island); })) {
      spdlog::error("request {}: island {} not run: {} threads busy and the queue full", job->request_id, island,
                    workers_.threads());
      finish_island(job);
    }
}

void PoolMember::remember(const std::string& id, double deadline_s) {
  // A replayed assignment is stale once its deadline has passed (on_assignment drops it): no longer needed then.
  seen_.remember(id, std::chrono::steady_clock::now() + std::chrono::seconds(60) +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(std::min(deadline_s, 86400.0))));
}

void PoolMember::run_island(const std::shared_ptr<Job>& job, int index) {
  const auto& ps = job->plan->mission.planner;
  const auto& search = *job->search;
  msg::IslandFeedback feedback;
  feedback.request_id(job->request_id);
  feedback.client_id(job->client_id);
  feedback.member_id(options_.node.name);
  feedback.island(static_cast<uint32_t>(index));
  feedback.iterations(static_cast<uint32_t>(ps.iterations));
  auto last_feedback = std::chrono::steady_clock::time_point{};
  msg::IslandCandidate candidate;
  candidate.request_id(job->job_id);
  candidate.member_id(options_.node.name);
  candidate.island(static_cast<uint32_t>(index));
  try {
    const auto result = island::run_island(
        index, island::RingTopology{job->total_islands}, search.algorithm(), search.problem(), search.settings(),
        search.policy(), *job->channel, job->termination, [&](int it, double best) {
          // 20 Hz is plenty for a progress bar; the last iteration always goes.
          const auto now = std::chrono::steady_clock::now();
          if (it < ps.iterations && now - last_feedback < std::chrono::milliseconds(50)) return;
          last_feedback = now;
          feedback.iteration(static_cast<uint32_t>(it));
          feedback.best_cost(best);
          feedback_.write(feedback);
        });
    candidate.x(result.run.best.x);
    candidate.cost(result.run.best.cost);
    candidate.evaluations(result.run.evaluations);
    candidate.stop_reason(optim::to_string(result.run.stop));
    candidate.convergence(result.run.convergence);
    candidate.migration_epochs(static_cast<uint32_t>(result.stats.epochs));
    candidate.migration_wait_ms(std::chrono::duration<double, std::milli>(result.stats.wait_time).count());
    if (result.stats.batches_missed > 0)
      spdlog::warn("request {}: island {} went on without migrants {} time(s)", job->request_id, index,
                   result.stats.batches_missed);
  } catch (const std::exception& e) {
    spdlog::error("request {}: island {} failed: {}", job->request_id, index, e.what());
    candidate.stop_reason("error");
  } catch (...) {
    spdlog::error("request {}: island {} failed", job->request_id, index);
    candidate.stop_reason("error");
  }
  if (!candidate.x().empty()) candidates_.write(candidate);
  finish_island(job);
}

void PoolMember::finish_island(const std::shared_ptr<Job>& job) {
  std::lock_guard lock(mutex_);
  if (--job->islands_left == 0) jobs_.erase(job->job_id);
  if (--running_islands_ == 0) idle_.notify_all();
}

void PoolMember::on_cancel(const msg::CancelRequest& cancel) {
  const std::string id = str(cancel.request_id());
  std::lock_guard lock(mutex_);
  for (auto& [job_id, job] : jobs_)
    if (job->request_id == id && job->client_id == str(cancel.client_id())) {
      job->termination.cancel();
      spdlog::info("request {}: canceled (job {})", id, job_id);
    }
  remember(id, 0);  // an assignment after its cancel never starts
}

void PoolMember::on_migrants(const msg::MigrantBatch& batch) {
  std::lock_guard lock(mutex_);
  if (auto it = jobs_.find(str(batch.request_id())); it != jobs_.end()) {
    const auto& job = *it->second;
    if (const auto bad = dds::check_migrants(batch, job.search->problem().dimension(),
                                             static_cast<std::size_t>(job.total_islands))) {
      spdlog::warn("request {}: dropped migrants: {}", str(batch.request_id()), bad->message);
      return;
    }
    job.channel->deliver(batch);
  } else if (!seen_.contains(str(batch.request_id())) && early_migrants_count_ < kMaxEarlyMigrantBatches) {
    early_migrants_[str(batch.request_id())].push_back(batch);
    ++early_migrants_count_;
  }
}

void PoolMember::run() {
  msg::PlannerStatus status;
  status.member_id(options_.node.name);
  char host[64] = {};
  ::gethostname(host, sizeof host - 1);
  status.host(host);
  status.islands(static_cast<uint32_t>(options_.islands));
  for (const auto& name : optim::algorithm_names()) status.algorithms().push_back(name);
  int ticks = 0;
  while (!dds::stop_requested()) {
    {
      std::lock_guard lock(mutex_);
      status.active_requests(static_cast<uint32_t>(jobs_.size()));
      if (++ticks % 240 == 0) {  // once a minute: what never got an assignment, what cannot come again
        early_migrants_.clear();
        early_migrants_count_ = 0;
        seen_.forget_expired(std::chrono::steady_clock::now());
      }
    }
    status.heartbeat(dds::now_ms());
    const auto before = std::chrono::steady_clock::now();
    status_.write(status);
    // A heartbeat late by kMemberTimeout makes the estimator give up on us: say so when writing it stalls.
    if (const auto took = std::chrono::steady_clock::now() - before; took > t::kHeartbeatPeriod)
      spdlog::warn("a heartbeat took {} ms to write",
                   std::chrono::duration_cast<std::chrono::milliseconds>(took).count());
    dds::sleep_unless_stopped(t::kHeartbeatPeriod);
  }
  std::unique_lock lock(mutex_);
  for (auto& [id, job] : jobs_) job->termination.cancel();
  idle_.wait_for(lock, std::chrono::seconds(5), [&] { return running_islands_ == 0; });
}

}  // namespace uavplan::planner
