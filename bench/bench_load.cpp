// The pool under load (issue 27): throughput (plans answered per second) and
// latency (p50, p95, as ratios of one request alone on the same idle pool)
// against the number of clients and of planners. Each client is its own
// process and DDS participant (tests/system/load_client), each planner one
// island; a request asks for one island. Every configuration gets a fresh
// system on its own random loopback domain. Ratios within one run only: the
// machine is shared.
#include <benchmark/benchmark.h>
#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "bench_process.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const fs::path& bin_dir() {
  static const fs::path dir = fs::read_symlink("/proc/self/exe").parent_path();
  return dir;
}

// What one request is, on one island. `iterations`: GEPSO, 30 particles x
// 3,000 iterations (about 0.1 s of a core): bound by the CPU, so on a
// machine of two cores more than two planners add no compute. `deadline`:
// 30 x 1,000,000 with a deadline of 1.5 s: every request runs its islands
// for its whole deadline (what a deadline is for), so the pool's throughput
// is its islands over the deadline.
enum Workload { kIterations = 0, kDeadline = 1 };
std::vector<std::string> request_options(int workload) {
  if (workload == kDeadline)
    return {"--particles", "30", "--iterations", "1000000", "--waypoints", "6", "--islands", "1", "--deadline", "1.5"};
  return {"--particles", "30", "--iterations", "3000", "--waypoints", "6", "--islands", "1", "--deadline", "60"};
}

class System {
 public:
  explicit System(int planners)
      : dir_(fs::temp_directory_path() / ("uavplan-bench-load-" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
    domain_ = static_cast<int>(std::random_device{}() % 200 + 10);
    start({"uavplan-world-model", "--world", std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml"});
    start({"uavplan-energy-estimator"});
    for (int i = 0; i < planners; ++i)
      start({"uavplan-planner", "--islands", "1", "--name", "bench-planner-" + std::to_string(i + 1)});
    ready_ = uavplan::bench::run(with_dds({(bin_dir() / "uavplan").string(), "status", "--wait-planners",
                                           std::to_string(planners), "--wait", "20"})) == 0;
  }
  ~System() {
    for (pid_t pid : pids_) ::kill(pid, SIGTERM);
    for (pid_t pid : pids_) uavplan::bench::wait_exit_code(pid);
    fs::remove_all(dir_);
  }
  [[nodiscard]] bool ready() const { return ready_; }

  /// `uavplan plan MISSION --via dds ARGS...` into a folder of its own: its
  /// exit code and wall time.
  int plan(const std::string& mission, std::vector<std::string> options, double& wall_s) {
    std::vector<std::string> argv{(bin_dir() / "uavplan").string(), "plan", mission, "--via", "dds", "--out",
                                  (dir_ / "plan").string()};
    argv.insert(argv.end(), options.begin(), options.end());
    const auto began = Clock::now();
    const int code = uavplan::bench::run(with_dds(std::move(argv)), (dir_ / "plan.log").string());
    wall_s = std::chrono::duration<double>(Clock::now() - began).count();
    return code;
  }

  /// `clients` load clients at once, each its requests one after the other;
  /// their summaries (nullopt for a client that failed).
  std::vector<nlohmann::json> load(int clients, int requests, int workload, double& wall_s) {
    std::vector<pid_t> pids;
    const auto began = Clock::now();
    for (int c = 0; c < clients; ++c) {
      std::vector<std::string> argv{(bin_dir() / "load_client").string(),
                                    std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml",
                                    "--count",
                                    std::to_string(requests),
                                    "--sequential",
                                    "--seed",
                                    std::to_string(1000 * c + 1)};
      const auto options = request_options(workload);
      argv.insert(argv.end(), options.begin(), options.end());
      pids.push_back(uavplan::bench::spawn(with_dds(std::move(argv)), out_file(c).string()));
    }
    for (pid_t pid : pids) uavplan::bench::wait_exit_code(pid);
    wall_s = std::chrono::duration<double>(Clock::now() - began).count();
    std::vector<nlohmann::json> summaries;
    for (int c = 0; c < clients; ++c) {
      std::ifstream in(out_file(c));
      std::string line, last;
      while (std::getline(in, line))
        if (!line.empty() && line[0] == '{') last = line;
      if (!last.empty()) summaries.push_back(nlohmann::json::parse(last));
    }
    return summaries;
  }

 private:
  std::vector<std::string> with_dds(std::vector<std::string> argv) const {
    argv.insert(argv.end(), {"--domain", std::to_string(domain_), "--profile", UAVPLAN_DEFAULT_PROFILE});
    return argv;
  }
  void start(std::vector<std::string> argv) {
    argv[0] = (bin_dir() / argv[0]).string();
    if (const pid_t pid = uavplan::bench::spawn(with_dds(std::move(argv))); pid > 0) pids_.push_back(pid);
  }
  [[nodiscard]] fs::path out_file(int client) const { return dir_ / ("client-" + std::to_string(client) + ".json"); }

  fs::path dir_;
  int domain_ = 0;
  bool ready_ = false;
  std::vector<pid_t> pids_;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Args: planners, clients, workload.
void pool_under_load(benchmark::State& state) {
  const int planners = static_cast<int>(state.range(0)), clients = static_cast<int>(state.range(1));
  const int workload = static_cast<int>(state.range(2));
  const int per_client = workload == kDeadline ? 2 : 8;
  System system(planners);
  if (!system.ready()) return state.SkipWithError("the planners did not come up");
  double one_wall = 0;
  const auto alone = system.load(1, 3, workload, one_wall);  // one request at a time on the idle pool
  if (alone.empty()) return state.SkipWithError("the single client failed");
  const double one = quantile(alone[0]["latencies_s"].get<std::vector<double>>(), 0.5);
  for (auto _ : state) {
    double wall = 0;
    const auto got = system.load(clients, per_client, workload, wall);
    std::vector<double> latencies;
    double planned = 0, busy = 0, unanswered = 0;
    // From the first request out to the last answer in: the clients' own
    // start (a participant, its discovery) is not the pool's time.
    std::uint64_t first = UINT64_MAX, last = 0;
    for (const auto& s : got) {
      first = std::min(first, s["first_sent_ms"].get<std::uint64_t>());
      last = std::max(last, s["last_answer_ms"].get<std::uint64_t>());
      const auto l = s["latencies_s"].get<std::vector<double>>();
      latencies.insert(latencies.end(), l.begin(), l.end());
      planned += s["codes"].value("NONE", 0) + s["codes"].value("NO_VALID_PATH", 0);
      busy += s["codes"].value("BUSY", 0);
      unanswered += s["unanswered"].get<double>();
    }
    if (static_cast<int>(got.size()) < clients || last <= first) return state.SkipWithError("a client failed");
    const double served_s = static_cast<double>(last - first) / 1000;
    state.SetIterationTime(served_s);
    state.counters["plans_per_s"] = planned / served_s;
    state.counters["clients_wall_s"] = wall;
    state.counters["p50_x_one"] = quantile(latencies, 0.5) / one;
    state.counters["p95_x_one"] = quantile(latencies, 0.95) / one;
    state.counters["one_request_s"] = one;
    state.counters["busy"] = busy;
    state.counters["unanswered"] = unanswered;
  }
}

// Issue 30: the orchard inspection (12 points, 13 legs, a round trip) through
// the pool on 1, 2 and 4 planners of one island, the legs one island each
// (400 iterations, about 1 s of a core): as many legs in flight as planners. Its wall time, and as a ratio of the
// 1-planner run's (the configurations run in this order in one process).
void mission_legs(benchmark::State& state) {
  static double one_planner_s = 0;
  const int planners = static_cast<int>(state.range(0));
  System system(planners);
  if (!system.ready()) return state.SkipWithError("the planners did not come up");
  for (auto _ : state) {
    double wall = 0;
    const int code = system.plan(std::string(UAVPLAN_EXAMPLES) + "/orchard-inspection.yaml",
                                 {"--islands", "1", "--iterations", "400", "--seed", "1"}, wall);
    if (code != 0) return state.SkipWithError("the mission did not plan");
    state.SetIterationTime(wall);
    if (planners == 1) one_planner_s = wall;
    state.counters["wall_s"] = wall;
    state.counters["x_one_planner"] = one_planner_s > 0 ? wall / one_planner_s : 0;
  }
}

}  // namespace

BENCHMARK(mission_legs)
    ->Name("pool/legs/planners")
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

// planners x clients, CPU-bound requests.
BENCHMARK(pool_under_load)
    ->Name("pool/iterations/planners_clients")
    ->ArgsProduct({{1, 2, 4}, {1, 4, 16}, {kIterations}})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);
// planners at 16 clients, deadline-bound requests.
BENCHMARK(pool_under_load)
    ->Name("pool/deadline/planners_clients")
    ->ArgsProduct({{1, 2, 4}, {16}, {kDeadline}})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);
