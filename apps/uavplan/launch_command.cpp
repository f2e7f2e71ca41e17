// `uavplan launch`: the whole system on this machine, on loopback: a world
// model, an energy estimator, N planners and the comparator, as child
// processes, until SIGINT or SIGTERM. A service that fails (exits non-zero
// or is killed) is started again, as deploy/systemd's units do it
// (Restart=on-failure, RestartSec=2), unless it keeps failing.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "dds_node.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/presets.hpp"

extern char** environ;

namespace uavplan::cli {

namespace {

struct LaunchArgs {
  std::string world;
  int planners = 2;
  int islands = 2;
  int domain = 0;
  std::string profile = UAVPLAN_DEFAULT_PROFILE;
  std::string log_dir = "out/logs";
  std::string state_dir = "out/state";  // what services keep across restarts
  bool comparator = true;
  bool restart = true;
  std::string preset;  // the pool's default planner; empty: whatever it was (or the product default)
};

std::atomic<bool> g_stop{false};
extern "C" void on_stop(int) { g_stop.store(true); }

using Clock = std::chrono::steady_clock;

// How `launch` restarts a failed service: the systemd units' policy, and
// their start limit (StartLimitBurst=5 in StartLimitIntervalSec=10 by
// default, here a minute: a service that keeps failing is left stopped).
constexpr auto kRestartDelay = std::chrono::seconds(2);
constexpr std::size_t kFailuresToGiveUp = 5;
constexpr auto kFailureWindow = std::chrono::seconds(60);

struct Child {
  std::string name;
  std::vector<std::string> argv;
  std::string log;
  pid_t pid = -1;
  std::deque<Clock::time_point> failures;  ///< within kFailureWindow
  std::optional<Clock::time_point> restart_at;
};

// The service binaries live next to this one (build/bin/).
std::string sibling(const std::string& name) {
  return (std::filesystem::read_symlink("/proc/self/exe").parent_path() / name).string();
}

// Starts (or, `again`, restarts: the log is appended to, not truncated,
// so the failure's last lines stay) one child.
void start(Child& c, bool again) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, c.log.c_str(), O_WRONLY | O_CREAT | (again ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  std::vector<std::string> argv = c.argv;
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  const int rc = posix_spawn(&c.pid, argv[0].c_str(), &files, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0) {
    c.pid = -1;
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  if (again)
    std::printf("restarted %-26s pid %d, log %s\n", c.name.c_str(), c.pid, c.log.c_str());
  else
    std::printf("started %-28s pid %d, log %s\n", c.name.c_str(), c.pid, c.log.c_str());
  std::fflush(stdout);
}

Child spawn(const std::string& name, std::vector<std::string> argv, const std::string& log) {
  Child c;
  c.name = name;
  c.argv = std::move(argv);
  c.log = log;
  start(c, false);
  return c;
}

// A child has exited with `status`: say so, and decide whether it runs again.
void note_exit(Child& c, int status, bool restart) {
  const bool failed = !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::printf("%s (pid %d) exited with %d; see its log\n", c.name.c_str(), c.pid, code);
  c.pid = -1;
  if (!failed || !restart) {
    std::fflush(stdout);
    return;
  }
  const auto now = Clock::now();
  c.failures.push_back(now);
  while (!c.failures.empty() && now - c.failures.front() > kFailureWindow) c.failures.pop_front();
  if (c.failures.size() >= kFailuresToGiveUp) {
    std::printf("%s failed %zu times within %llds: not restarted\n", c.name.c_str(), c.failures.size(),
                static_cast<long long>(kFailureWindow.count()));
  } else {
    c.restart_at = now + kRestartDelay;
    std::printf("%s: restarting in %llds\n", c.name.c_str(), static_cast<long long>(kRestartDelay.count()));
    std::ofstream(c.log, std::ios::app) << "--- uavplan launch: exited with " << code << ", restarted ---\n";
  }
  std::fflush(stdout);
}

void stop_all(std::vector<Child>& children) {
  for (const auto& c : children)
    if (c.pid > 0) ::kill(c.pid, SIGTERM);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (auto& c : children) {
    while (c.pid > 0 && ::waitpid(c.pid, nullptr, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > give_up) {
        ::kill(c.pid, SIGKILL);
        ::waitpid(c.pid, nullptr, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    c.pid = -1;
  }
}

int run_launch(const LaunchArgs& a) {
  if (!std::filesystem::exists(a.profile)) throw std::invalid_argument("--profile " + a.profile + " does not exist");
  std::filesystem::create_directories(a.log_dir);
  std::filesystem::create_directories(a.state_dir);
  const std::string default_planner_file = a.state_dir + "/default-planner";
  if (!a.preset.empty()) {  // latched as set-default-planner would, so that it also survives a restart
    if (!planning::is_planner_name(a.preset))
      throw std::invalid_argument("--preset: '" + a.preset + "' is neither a preset (" + planning::preset_names() +
                                  ") nor an algorithm");
    io::write_file_atomically(default_planner_file, a.preset + "\n");
  }
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  const std::vector<std::string> common{"--domain", std::to_string(a.domain), "--profile", a.profile};
  const auto with = [&](std::vector<std::string> v) {
    v.insert(v.end(), common.begin(), common.end());
    return v;
  };
  std::vector<Child> children;
  try {
    std::vector<std::string> wm = with({sibling("uavplan-world-model")});
    if (!a.world.empty()) wm.insert(wm.end(), {"--world", a.world});
    children.push_back(spawn("world-model", wm, a.log_dir + "/world-model.log"));
    children.push_back(spawn("energy-estimator",
                             with({sibling("uavplan-energy-estimator"), "--state", default_planner_file}),
                             a.log_dir + "/energy-estimator.log"));
    if (a.comparator)
      children.push_back(spawn("comparator", with({sibling("uavplan-comparator")}), a.log_dir + "/comparator.log"));
    for (int i = 0; i < a.planners; ++i) {
      const std::string name = "planner-" + std::to_string(i + 1);
      children.push_back(
          spawn(name, with({sibling("uavplan-planner"), "--islands", std::to_string(a.islands), "--name", name}),
                a.log_dir + "/" + name + ".log"));
    }
  } catch (...) {
    stop_all(children);
    throw;
  }
  std::printf("uavplan system up on domain %d (%d planner(s) x %d island(s)); Ctrl-C stops it\n", a.domain, a.planners,
              a.islands);
  std::fflush(stdout);
  while (!g_stop.load()) {
    for (auto& c : children) {
      int status = 0;
      if (c.pid > 0 && ::waitpid(c.pid, &status, WNOHANG) == c.pid) note_exit(c, status, a.restart);
      if (c.pid < 0 && c.restart_at && Clock::now() >= *c.restart_at) {
        c.restart_at.reset();
        try {
          start(c, true);
        } catch (const std::exception& e) {  // the binary is gone: the rest keep serving
          std::printf("%s: %s\n", c.name.c_str(), e.what());
          std::fflush(stdout);
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  stop_all(children);
  std::printf("uavplan system stopped\n");
  return kSuccess;
}

}  // namespace

Action add_launch_command(CLI::App& app) {
  auto a = std::make_shared<LaunchArgs>();
  CLI::App* cmd = app.add_subcommand("launch", "Start the whole system on this machine (loopback) until Ctrl-C");
  cmd->add_option("--world", a->world, "Mission file whose world the world model serves at start");
  cmd->add_option("--planners", a->planners, "Planner-pool members")->check(CLI::Range(0, 32))->capture_default_str();
  cmd->add_option("--islands", a->islands, "Islands per planner")
      ->check(CLI::Range(1, uavplan::mission::limits::kMaxIslandsPerMember))
      ->capture_default_str();
  cmd->add_option("--domain", a->domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  cmd->add_option("--profile", a->profile, "Fast DDS XML profile")->capture_default_str();
  cmd->add_option("--log-dir", a->log_dir, "Where each service logs")->capture_default_str();
  cmd->add_option("--state-dir", a->state_dir, "Where services keep state across restarts (the default planner)")
      ->capture_default_str();
  cmd->add_option("--preset", a->preset,
                  "The pool's default planner, a preset (default | paper) or an algorithm: what `plan --via dds "
                  "--algorithm default` runs (kept in --state-dir)");
  cmd->add_flag("!--no-comparator", a->comparator, "Leave out uavplan-comparator (RRT* for --compare requests)");
  cmd->add_flag("!--no-restart", a->restart,
                "Leave a service that fails stopped (by default it is started again after 2 s, as the systemd "
                "units do, unless it failed 5 times within a minute)");
  return [a] { return exit_code_of([&] { return run_launch(*a); }); };
}

}  // namespace uavplan::cli
