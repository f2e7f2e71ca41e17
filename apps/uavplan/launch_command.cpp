// `uavplan launch`: the whole system on this machine, on loopback: a world
// model, an energy estimator, N planners and the comparator, as child
// processes, until SIGINT or SIGTERM. A service that fails (exits non-zero
// or is killed) is started again, as deploy/systemd's units do it
// (Restart=on-failure, RestartSec=2), unless it keeps failing.
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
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

// Why a log path cannot take a service's log, or "" if it can. A symlink or a
// FIFO there is the user's: launch neither writes through it nor removes it.
std::string log_refusal(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return "";  // absent: launch creates it
  if (S_ISLNK(st.st_mode)) return "is a symbolic link";
  if (!S_ISREG(st.st_mode)) return "is not a regular file";
  return "";
}

// Opens a service's log for writing, never through a symlink (O_NOFOLLOW)
// and never blocking on a FIFO (O_NONBLOCK until it is known to be a file).
int open_log(const std::string& path, bool append) {
  const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | (append ? O_APPEND : 0), 0644);
  if (fd < 0) throw std::runtime_error("cannot open log " + path + ": " + std::strerror(errno));
  struct stat st {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  if (!regular || (!append && ::ftruncate(fd, 0) != 0)) {
    const std::string why = regular ? std::strerror(errno) : "not a regular file";
    ::close(fd);
    throw std::runtime_error("cannot write log " + path + ": " + why);
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return fd;
}

// Starts (or, `again`, restarts: the log is appended to, not truncated,
// so the failure's last lines stay) one child.
void start(Child& c, bool again) {
  const int log = open_log(c.log, again);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_adddup2(&files, log, 1);
  posix_spawn_file_actions_adddup2(&files, log, 2);
  std::vector<std::string> argv = c.argv;
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  const int rc = posix_spawn(&c.pid, argv[0].c_str(), &files, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  ::close(log);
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
    try {
      const int log = open_log(c.log, true);
      const std::string line = "--- uavplan launch: exited with " + std::to_string(code) + ", restarted ---\n";
      if (::write(log, line.data(), line.size()) < 0) std::printf("%s: log not written\n", c.name.c_str());
      ::close(log);
    } catch (const std::exception& e) {  // start() will say it again; the others keep serving
      std::printf("%s: %s\n", c.name.c_str(), e.what());
    }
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
  if (!a.preset.empty() && !planning::is_planner_name(a.preset))
    throw std::invalid_argument("--preset: '" + a.preset + "' is neither a preset (" + planning::preset_names() +
                                ") nor an algorithm");
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  const std::vector<std::string> common{"--domain", std::to_string(a.domain), "--profile", a.profile};
  const auto with = [&](std::vector<std::string> v) {
    v.insert(v.end(), common.begin(), common.end());
    return v;
  };
  std::vector<Child> children;
  const auto add = [&](const std::string& name, std::vector<std::string> argv) {
    Child& c = children.emplace_back();
    c.name = name;
    c.argv = std::move(argv);
    c.log = a.log_dir + "/" + name + ".log";
  };
  std::vector<std::string> wm = with({sibling("uavplan-world-model")});
  if (!a.world.empty()) wm.insert(wm.end(), {"--world", a.world});
  add("world-model", wm);
  add("energy-estimator", with({sibling("uavplan-energy-estimator"), "--state", default_planner_file}));
  if (a.comparator) add("comparator", with({sibling("uavplan-comparator")}));
  for (int i = 0; i < a.planners; ++i) {
    const std::string name = "planner-" + std::to_string(i + 1);
    add(name, with({sibling("uavplan-planner"), "--islands", std::to_string(a.islands), "--name", name}));
  }
  for (const auto& c : children)  // before any is started: a refused log starts nothing
    if (const std::string why = log_refusal(c.log); !why.empty())
      throw std::invalid_argument("--log-dir: " + c.log + " " + why +
                                  "; launch writes no log through it: move it, or choose another --log-dir");
  if (!a.preset.empty())  // latched as set-default-planner would, so that it also survives a restart
    io::write_file_atomically(default_planner_file, a.preset + "\n");
  try {
    for (auto& c : children) start(c, false);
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
        } catch (const std::exception& e) {  // its binary or log is gone: the rest keep serving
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
