#include "comparator.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "convert.hpp"
#include "uavplan/planning/comparison.hpp"
#include "validation.hpp"

namespace uavplan::comparator {

namespace t = dds::topics;

namespace {
// How long a compared request may wait for the pool's result (beyond its
// own deadline) and for the world it names.
constexpr auto kResultSlack = std::chrono::seconds(10);
constexpr std::size_t kEarlyResultsKept = 256;
}  // namespace

Comparator::Comparator(const dds::NodeOptions& node, const ComparatorOptions& options)
    : node_options_(node),
      options_(options),
      node_(node),
      reports_(node_.writer<msg::ComparisonReport, msg::ComparisonReportPubSubType>(t::kComparison.name,
                                                                                    t::kComparison.qos)),
      heartbeat_(node_, node.name, "comparator") {
  worker_ = std::thread([this] { work(); });
  node_.reader<msg::WorldSnapshot, msg::WorldSnapshotPubSubType>(
      t::kWorld.name, t::kWorld.qos, [this](const msg::WorldSnapshot& w, const auto&) { on_world(w); });
  node_.reader<msg::PlanResult, msg::PlanResultPubSubType>(
      t::kPlanResult.name, t::kPlanResult.qos, [this](const msg::PlanResult& r, const auto&) { on_result(r); });
  node_.reader<msg::CancelRequest, msg::CancelRequestPubSubType>(
      t::kPlanCancel.name, t::kPlanCancel.qos, [this](const msg::CancelRequest& c, const auto&) { on_cancel(c); });
  node_.reader<msg::PlanRequest, msg::PlanRequestPubSubType>(
      t::kPlanRequest.name, t::kPlanRequest.qos,
      [this](const msg::PlanRequest& r, const auto& info) { on_request(r, info); });
}

Comparator::~Comparator() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    running_termination_.cancel();
  }
  queued_.notify_all();
  worker_.join();
}

void Comparator::on_world(const msg::WorldSnapshot& w) {
  if (dds::check_world(w.world())) return spdlog::warn("ignoring an invalid world snapshot");
  if (dds::world_version(w.world()) != w.version())
    return spdlog::warn("ignoring a world whose version is not its content");
  std::lock_guard lock(mutex_);
  worlds_.put(w);
  promote_ready();
}

void Comparator::on_request(const msg::PlanRequest& r, const dds::fdds::SampleInfo& info) {
  if (!r.compare() && !options_.always) return;
  // History replayed to a comparator that joined late is not a request to it.
  if (stale_.before_start(info) || dds::StaleFilter::expired(info, r.deadline_s())) return;
  if (const auto bad = dds::check_request(r)) return report(r, bad->code, bad->message);
  std::lock_guard lock(mutex_);
  const std::string id = str(r.request_id());
  if (waiting_.count(id)) return;
  const auto wait = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(r.deadline_s()));
  Job job{r, std::nullopt, Clock::now() + wait + kResultSlack};
  if (auto early = early_results_.find(id); early != early_results_.end()) {
    job.pool = early->second;
    early_results_.erase(early);
  }
  waiting_.emplace(id, std::move(job));
  promote_ready();
}

void Comparator::on_result(const msg::PlanResult& sample) {
  msg::PlanResult result = sample;
  result.convergence().clear();  // not compared, and up to 8 MB a result
  std::lock_guard lock(mutex_);
  const std::string id = str(result.request_id());
  const auto it = waiting_.find(id);
  if (it == waiting_.end()) {
    // The estimator may answer before our copy of the request arrives.
    if (early_results_.size() >= kEarlyResultsKept) early_results_.erase(early_results_.begin());
    early_results_[id] = std::move(result);
    return;
  }
  it->second.pool = std::move(result);
  promote_ready();
}

void Comparator::on_cancel(const msg::CancelRequest& c) {
  std::lock_guard lock(mutex_);
  const std::string id = str(c.request_id());
  if (running_ == id) running_termination_.cancel();  // the worker reports CANCELED
  for (auto it = queue_.begin(); it != queue_.end(); ++it)
    if (str(it->first.request.request_id()) == id) {
      queue_.erase(it);
      break;
    }
  // A canceled request's result is CANCELED: promote_ready reports it.
}

std::shared_ptr<const msg::WorldSnapshot> Comparator::world_for(const msg::PlanRequest& r) {
  return worlds_.find(r.world_version());
}

void Comparator::promote_ready() {
  const auto now = Clock::now();
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    const Job& job = it->second;
    const auto world = world_for(job.request);
    if (job.pool && job.pool->code() != msg::NONE && job.pool->code() != msg::NO_VALID_PATH) {
      // Nothing to compare with: say why, in the pool's own terms.
      report(job.request, job.pool->code(),
             "the pool answered " + std::string(dds::to_string(job.pool->code())) + ": " + str(job.pool->message()) +
                 "; nothing to compare");
    } else if (job.pool && world) {
      queue_.emplace_back(job, world->world());
      queued_.notify_one();
    } else if (now >= job.expires) {
      report(job.request, job.pool ? msg::NO_WORLD : msg::TIMEOUT,
             job.pool ? "the world the request names never reached the comparator"
                      : "no result from the pool before the request's deadline");
    } else {
      ++it;
      continue;
    }
    it = waiting_.erase(it);
  }
}

void Comparator::work() {
  std::unique_lock lock(mutex_);
  while (true) {
    queued_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    auto [job, world] = std::move(queue_.front());
    queue_.pop_front();
    running_ = str(job.request.request_id());
    running_termination_ = optim::Termination();
    const optim::Termination termination = running_termination_;
    lock.unlock();
    compare(job, world, termination);
    lock.lock();
    running_.clear();
  }
}

void Comparator::compare(const Job& job, const msg::WorldData& world, const optim::Termination& termination) {
  const msg::PlanRequest& r = job.request;
  try {
    const mission::Mission m = dds::mission_from_request(r, world, 1);
    planning::PlanResult planned = dds::plan_result_from_msg(*job.pool);
    planned.energy_ignored = r.energy_ignored();
    const double budget = planning::baseline_budget(m, planned, options_.budget_s);
    const auto c = planning::compare_with_baselines(m, planned, budget, termination, options_.workers);
    if (termination.canceled()) return report(r, msg::CANCELED, "canceled while the OMPL planners ran");
    msg::ComparisonReport out = report_for(r, msg::NONE);
    out.budget_s(budget);
    out.pool(dds::figures_to_msg(c.planned));
    out.margin_m(c.margin_m);
    dds::baselines_to_report(c, out);
    std::string sides;
    for (const auto& b : c.baselines)
      sides += planning::sampler_found(b.world)
                   ? fmt::format(", {} J_total {:.3f} (first solution {:.3f} s)", b.world.algorithm,
                                 b.world.cost.J_total, b.world.time_to_first_solution_s)
                   : fmt::format(", {} found no path", b.world.algorithm);
    // Without waypoints for a side, the client says it found none.
    spdlog::info("request {}: {} J_total {:.3f} in {:.3f} s, a {:.3f} s budget each{}", str(r.request_id()),
                 c.planned.algorithm, c.planned.cost.J_total, c.planned.wall_time_s, budget, sides);
    publish(std::move(out));
  } catch (const std::exception& e) {  // a request we could not plan must not stop the service
    report(r, msg::INVALID_REQUEST, e.what());
  }
}

msg::ComparisonReport Comparator::report_for(const msg::PlanRequest& r, msg::ErrorCode code) {
  msg::ComparisonReport out;
  out.request_id(str(r.request_id()));
  out.client_id(str(r.client_id()));
  out.code(code);
  out.seed(r.planner().seed());
  return out;
}

void Comparator::report(const msg::PlanRequest& r, msg::ErrorCode code, const std::string& message) {
  msg::ComparisonReport out = report_for(r, code);
  out.message(message.substr(0, 500));
  spdlog::info("request {}: {} ({})", str(r.request_id()), dds::to_string(code), message);
  publish(std::move(out));
}

void Comparator::publish(msg::ComparisonReport report) {
  report.comparator_id(node_options_.name);
  reports_.write(report);
  ++compared_;
}

void Comparator::run() {
  while (!dds::stop_requested()) {
    std::string detail;
    {
      std::lock_guard lock(mutex_);
      promote_ready();
      detail = std::to_string(compared_.load()) + " report(s), " + std::to_string(waiting_.size() + queue_.size()) +
               " waiting" + (running_.empty() ? "" : ", OMPL planners on " + running_) +
               (options_.always ? ", --always" : "");
    }
    heartbeat_.beat(detail);
    dds::sleep_unless_stopped(t::kHeartbeatPeriod);
  }
}

}  // namespace uavplan::comparator
