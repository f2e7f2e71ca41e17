// DDS Security's overhead, measured in one run (issue 19): the same system
// twice on loopback, plain and secured (deploy/security/make-security, a
// profile per identity by deploy/render-profile), each service a process of
// its own. Rounds interleave the two, under a background load of one busy
// thread, and time what a user waits for: `uavplan status --wait-planners 2`
// (discovery of a new client process) and `uavplan plan --via dds` (the
// whole command: discovery and the plan). Reported: the medians and their
// ratio, secured / plain.
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench_process.hpp"

namespace {

namespace fs = std::filesystem;

using uavplan::bench::run;
using uavplan::bench::spawn;

class System {
 public:
  // secured: every process with an identity of its own from `dir`.
  System(const fs::path& dir, bool secured) : dir_(dir), domain_(static_cast<int>(std::random_device{}() % 200 + 10)) {
    const fs::path src = fs::path(UAVPLAN_EXAMPLES).parent_path();
    const std::string loopback = (src / "deploy/fastdds/loopback-udp.xml").string();
    fs::create_directories(dir_);
    if (secured)
      ok_ = run({(src / "deploy/security/make-security").string(), (dir_ / "sec").string(), "gcs:gcs",
                 "world-model:world-model", "estimator:estimator", "planner:planner-1", "planner:planner-2"}) == 0;
    for (const std::string id : {"gcs", "world-model", "estimator", "planner-1", "planner-2"}) {
      const std::string profile = (dir_ / (id + ".xml")).string();
      if (secured)
        ok_ = ok_ && run({(src / "deploy/render-profile").string(), loopback, "--security", (dir_ / "sec").string(),
                          "--identity", id},
                         profile) == 0;
      profiles_[id] = secured ? profile : loopback;
    }
    const auto bin = fs::read_symlink("/proc/self/exe").parent_path();
    start({(bin / "uavplan-world-model").string(), "--world", std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml"},
          "world-model");
    start({(bin / "uavplan-energy-estimator").string()}, "estimator");
    for (const std::string id : {"planner-1", "planner-2"})
      start({(bin / "uavplan-planner").string(), "--islands", "2", "--name", id}, id);
    ok_ = ok_ && client({"status", "--wait-planners", "2", "--wait", "30"}) == 0;
  }
  ~System() {
    for (pid_t pid : pids_) ::kill(pid, SIGTERM);
    for (pid_t pid : pids_) ::waitpid(pid, nullptr, 0);
  }
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  [[nodiscard]] bool ok() const { return ok_; }

  // `uavplan ARGS` as the GCS client of this system; its exit code.
  int client(std::vector<std::string> args) const {
    const auto bin = fs::read_symlink("/proc/self/exe").parent_path();
    args.insert(args.begin(), (bin / "uavplan").string());
    for (const std::string& a :
         {std::string("--domain"), std::to_string(domain_), std::string("--profile"), profiles_.at("gcs")})
      args.push_back(a);
    return run(args);
  }
  [[nodiscard]] std::string out(const std::string& name) const { return (dir_ / name).string(); }

 private:
  void start(std::vector<std::string> argv, const std::string& id) {
    for (const std::string& a :
         {std::string("--domain"), std::to_string(domain_), std::string("--profile"), profiles_.at(id)})
      argv.push_back(a);
    if (const pid_t pid = spawn(argv); pid > 0) pids_.push_back(pid);
  }
  fs::path dir_;
  int domain_;
  bool ok_ = true;
  std::map<std::string, std::string> profiles_;
  std::vector<pid_t> pids_;
};

double seconds_of(const System& s, const std::vector<std::string>& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const int code = s.client(args);
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return code == 0 ? t : -1;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

void secured_against_plain(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / ("uavplan-bench-security-" + std::to_string(::getpid()));
  const System plain(dir / "plain", false), secured(dir / "secured", true);
  if (!plain.ok() || !secured.ok()) {
    state.SkipWithError("a system did not come up (make-security, render-profile or the services)");
    fs::remove_all(dir);
    return;
  }
  std::atomic<bool> stop{false};
  std::thread load([&] {  // the background load: one core kept busy
    volatile double x = 1;
    while (!stop.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
  });
  std::vector<double> discovery[2], plans[2];
  int failed = 0;
  for (auto _ : state) {
    for (int side = 0; side < 2; ++side) {  // interleaved: plain, secured, plain, ...
      const System& s = side == 0 ? plain : secured;
      const double d = seconds_of(s, {"status", "--wait-planners", "2", "--wait", "30"});
      const double p = seconds_of(
          s, {"plan", std::string(UAVPLAN_EXAMPLES) + "/orchard.yaml", "--via", "dds", "--out", s.out("plan")});
      if (d < 0 || p < 0) ++failed;
      if (d >= 0) discovery[side].push_back(d);
      if (p >= 0) plans[side].push_back(p);
    }
  }
  stop = true;
  load.join();
  fs::remove_all(dir);
  if (failed > 0) state.SkipWithError("a status or plan command failed");
  state.counters["discovery_plain_s"] = median(discovery[0]);
  state.counters["discovery_secured_s"] = median(discovery[1]);
  state.counters["discovery_ratio"] = median(discovery[1]) / median(discovery[0]);
  state.counters["plan_plain_s"] = median(plans[0]);
  state.counters["plan_secured_s"] = median(plans[1]);
  state.counters["plan_ratio"] = median(plans[1]) / median(plans[0]);
  // The spread, to tell one slow mode from a shift of every run.
  for (int side = 0; side < 2; ++side)
    if (!plans[side].empty()) {
      const auto [lo, hi] = std::minmax_element(plans[side].begin(), plans[side].end());
      state.counters[side == 0 ? "plan_plain_min_s" : "plan_secured_min_s"] = *lo;
      state.counters[side == 0 ? "plan_plain_max_s" : "plan_secured_max_s"] = *hi;
    }
}

}  // namespace

BENCHMARK(secured_against_plain)
    ->Name("security/secured_against_plain")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(10);
