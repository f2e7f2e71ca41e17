#pragma once
// What every service executable shares: --domain/--profile/--name options,
// spdlog, and stopping cleanly on SIGINT/SIGTERM.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <functional>
#include <string>

#include "dds_node.hpp"

namespace uavplan::dds {

/// Adds --domain, --profile (default: deploy/fastdds/loopback.xml) and
/// --name to `app`; fills `options`.
void add_node_options(CLI::App& app, NodeOptions& options, const std::string& default_name);

/// Installs SIGINT/SIGTERM handlers; `stop_requested()` turns true on either.
void install_stop_handlers();
bool stop_requested();
/// Sleeps up to `period`, returning early when a stop is requested.
void sleep_unless_stopped(std::chrono::milliseconds period);

/// Installs the stop handlers, runs `body` (build the service, serve until a
/// stop), logs what ends it, and ends the process (exit_process: no DDS
/// goodbye) with 0, or 2 on an exception.
[[noreturn]] void serve(const std::string& what, const NodeOptions& options, const std::function<void()>& body);

/// hostname:pid, a default instance name unique on a GCS network.
std::string default_instance_name(const std::string& service);
std::uint64_t now_ms();

}  // namespace uavplan::dds
