#include "service_main.hpp"

#include <unistd.h>

#include <spdlog/spdlog.h>

#include <csignal>
#include <thread>

namespace uavplan::dds {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }
}  // namespace

void add_node_options(CLI::App& app, NodeOptions& options, const std::string& default_name) {
  options.name = default_name;
  options.profile = UAVPLAN_DEFAULT_PROFILE;
  options.log_security_events = true;
  app.add_option("--domain", options.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--profile", options.profile, "Fast DDS XML profile (e.g. deploy/fastdds/loopback.xml)")
      ->capture_default_str();
  app.add_option("--name", options.name, "Instance name")->capture_default_str();
}

void install_stop_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool stop_requested() { return g_stop.load(); }

void sleep_unless_stopped(std::chrono::milliseconds period) {
  const auto until = std::chrono::steady_clock::now() + period;
  while (!stop_requested() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

void serve(const std::string& what, const NodeOptions& options, const std::function<void()>& body) {
  install_stop_handlers();
  int code = 0;
  try {
    spdlog::info("{} '{}' starting on domain {}", what, options.name, options.domain);
    body();
    spdlog::info("{} stopping", what);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", what, e.what());
    code = 2;
  }
  spdlog::default_logger()->flush();
  exit_process(code);
}

std::string default_instance_name(const std::string& service) {
  char host[64] = {};
  ::gethostname(host, sizeof host - 1);
  // Names travel as string<64>: keep them short rather than let them be cut.
  return (service + "@" + std::string(host).substr(0, 24) + ":" + std::to_string(::getpid())).substr(0, 63);
}

std::uint64_t now_ms() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

}  // namespace uavplan::dds
