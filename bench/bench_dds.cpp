// Request to result through the running services against the same islands
// in one process, measured in one run: the orchard mission, GEPSO 100 x 100,
// 2 planners x 2 islands over DDS against 4 islands in process. The services
// are started here, on a random loopback domain.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>

#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <thread>

#include "bench_fixture.hpp"
#include "bench_process.hpp"
#include "convert.hpp"
#include "planning_client.hpp"
#include "uavplan/planning/planner.hpp"

using namespace uavplan;

namespace {

class Services {
 public:
  explicit Services(int islands_per_planner) {
    domain_ = static_cast<int>(std::random_device{}() % 200 + 10);
    const auto bin = std::filesystem::read_symlink("/proc/self/exe").parent_path();
    const std::vector<std::string> common{"--domain", std::to_string(domain_), "--profile", UAVPLAN_DEFAULT_PROFILE};
    start({(bin / "uavplan-world-model").string(), "--world", std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml"}, common);
    start({(bin / "uavplan-energy-estimator").string()}, common);
    const std::string k = std::to_string(islands_per_planner);
    start({(bin / "uavplan-planner").string(), "--islands", k, "--name", "bench-planner-1"}, common);
    start({(bin / "uavplan-planner").string(), "--islands", k, "--name", "bench-planner-2"}, common);
  }
  ~Services() {
    for (pid_t pid : pids_) ::kill(pid, SIGTERM);
    for (pid_t pid : pids_) ::waitpid(pid, nullptr, 0);
  }
  [[nodiscard]] int domain() const { return domain_; }

 private:
  void start(std::vector<std::string> argv, const std::vector<std::string>& common) {
    argv.insert(argv.end(), common.begin(), common.end());
    if (const pid_t pid = bench::spawn(std::move(argv)); pid > 0) pids_.push_back(pid);
  }
  int domain_ = 0;
  std::vector<pid_t> pids_;
};

// One system per island count, started on first use and kept for the run.
Services& services(int islands_per_planner) {
  static std::map<int, std::unique_ptr<Services>> systems;
  auto& s = systems[islands_per_planner];
  if (!s) s = std::make_unique<Services>(islands_per_planner);
  return *s;
}

// The bench's client on the services of `planners` planners; nullptr (the
// benchmark skipped) when the planners did not come up.
std::unique_ptr<uavplan::dds::PoolClient> bench_client(benchmark::State& state, int planners) {
  uavplan::dds::NodeOptions node;
  node.domain = services(planners).domain();
  node.profile = UAVPLAN_DEFAULT_PROFILE;
  node.name = "bench-client";
  auto client = std::make_unique<uavplan::dds::PoolClient>(node);
  if (client->view(std::chrono::seconds(2)).planners.size() < 2) {
    state.SkipWithError("the planners did not come up");
    return nullptr;
  }
  return client;
}

void through_services(benchmark::State& state) {
  const auto client_ptr = bench_client(state, static_cast<int>(state.range(0)));
  if (!client_ptr) return;
  auto& client = *client_ptr;
  const std::atomic<bool> never{false};
  auto m = bench::orchard();
  double wait_ms = 0, service_s = 0;
  const std::atomic<bool>& no_cancel = never;
  client.plan(m, {}, {}, no_cancel);  // warm up: discovery, world check
  for (auto _ : state) {
    const auto outcome = client.plan(m, {}, {}, no_cancel);
    if (outcome.result.code() != msg::NONE && outcome.result.code() != msg::NO_VALID_PATH) {
      state.SkipWithError(uavplan::dds::to_string(outcome.result.code()));
      return;
    }
    wait_ms += outcome.result.migration_wait_ms_per_epoch();
    service_s += outcome.result.wall_time_s();
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["migration_wait_ms_per_epoch"] = wait_ms / n;
  state.counters["estimator_request_to_result_ms"] = 1000 * service_s / n;
}

// A request canceled 200 ms in, far from done (60,000 iterations): the time
// from the cancel to its CANCELED answer. (system.cancel prints it and
// asserts no speed.)
void cancel_to_answer(benchmark::State& state) {
  const auto client_ptr = bench_client(state, 1);
  if (!client_ptr) return;
  auto& client = *client_ptr;
  auto m = bench::orchard();
  m.planner.iterations = 60000;
  double cancel_ms = 0;
  for (auto _ : state) {
    std::atomic<bool> cancel{false};
    std::chrono::steady_clock::time_point canceled_at;
    std::thread canceller([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      canceled_at = std::chrono::steady_clock::now();
      cancel.store(true);
    });
    const auto outcome = client.plan(m, {}, {}, cancel);
    const auto answered = std::chrono::steady_clock::now();
    canceller.join();
    if (outcome.result.code() != msg::CANCELED) {
      state.SkipWithError(uavplan::dds::to_string(outcome.result.code()));
      return;
    }
    cancel_ms += std::chrono::duration<double, std::milli>(answered - canceled_at).count();
  }
  state.counters["cancel_to_answer_ms"] = cancel_ms / static_cast<double>(state.iterations());
}

void in_process(benchmark::State& state) {
  auto m = bench::orchard();
  m.planner.islands = static_cast<int>(2 * state.range(0));
  double wait_ms = 0;
  for (auto _ : state) wait_ms += planning::plan_mission(m, {}, {}).migration_wait_ms_per_epoch;
  state.counters["migration_wait_ms_per_epoch"] = wait_ms / static_cast<double>(state.iterations());
}

}  // namespace

// Arg: islands per planner. 2 planners x 1 island leaves one core per island,
// so the wait per epoch is the transport's; 2 x 2 is the target case.
BENCHMARK(in_process)
    ->Name("orchard/in_process_islands_2x")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3);
BENCHMARK(through_services)
    ->Name("orchard/dds_2_planners_x")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3);
BENCHMARK(cancel_to_answer)->Name("orchard/dds_cancel")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
