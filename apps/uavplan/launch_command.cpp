// `uavplan launch`: the whole system on this machine, on loopback: a world
// model, an energy estimator, N planners and the comparator, as child
// processes, until SIGINT or SIGTERM.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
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
  std::string preset;  // the pool's default planner; empty: whatever it was (or the product default)
};

std::atomic<bool> g_stop{false};
extern "C" void on_stop(int) { g_stop.store(true); }

struct Child {
  std::string name;
  pid_t pid = -1;
};

// The service binaries live next to this one (build/bin/).
std::string sibling(const std::string& name) {
  return (std::filesystem::read_symlink("/proc/self/exe").parent_path() / name).string();
}

Child spawn(const std::string& name, std::vector<std::string> argv, const std::string& log) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  Child c{name, -1};
  const int rc = posix_spawn(&c.pid, argv[0].c_str(), &files, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  std::printf("started %-28s pid %d, log %s\n", name.c_str(), c.pid, log.c_str());
  return c;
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
      if (c.pid > 0 && ::waitpid(c.pid, &status, WNOHANG) == c.pid) {
        std::printf("%s (pid %d) exited with %d; see its log\n", c.name.c_str(), c.pid,
                    WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
        std::fflush(stdout);
        c.pid = -1;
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
  return [a] { return exit_code_of([&] { return run_launch(*a); }); };
}

}  // namespace uavplan::cli
