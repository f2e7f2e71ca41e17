#pragma once
// Processes the benchmarks start: services, the uavplan command, the
// deploy scripts. Always argv, never a shell (rule 2).
#include <fcntl.h>
#include <sched.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

extern char** environ;

namespace uavplan::bench {

/// Starts argv with stdout to `out` ("" : /dev/null) and stderr to
/// /dev/null; its pid, or -1 when it could not start.
inline pid_t spawn(std::vector<std::string> argv, const std::string& out = "") {
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, out.empty() ? "/dev/null" : out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  posix_spawn_file_actions_addopen(&files, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  if (posix_spawn(&pid, raw[0], &files, nullptr, raw.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&files);
  return pid;
}

/// Waits for `pid`; its exit code, 128 + the signal that ended it, or -1.
inline int wait_exit_code(pid_t pid) {
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Runs argv to its end; its exit code (-1: it could not run).
inline int run(const std::vector<std::string>& argv, const std::string& out = "") {
  return wait_exit_code(spawn(argv, out));
}

/// Runs argv to its end on CPU 0 only (what "one core" means in a target),
/// output to /dev/null; its exit code. fork + sched_setaffinity + execv:
/// posix_spawn cannot set the affinity.
inline int run_on_one_core(const std::vector<std::string>& argv) {
  const pid_t pid = fork();
  if (pid == 0) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(0, &one);
    sched_setaffinity(0, sizeof one, &one);
    if (std::freopen("/dev/null", "w", stdout) == nullptr || std::freopen("/dev/null", "w", stderr) == nullptr)
      _exit(126);
    std::vector<char*> raw;
    for (const auto& a : argv) raw.push_back(const_cast<char*>(a.c_str()));
    raw.push_back(nullptr);
    execv(raw[0], raw.data());
    _exit(127);
  }
  return wait_exit_code(pid);
}

}  // namespace uavplan::bench
