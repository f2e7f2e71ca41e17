// One GCS client (one DDS participant) that loads the running system:
// `--count N --over S` sends N plan requests evenly over S seconds without
// waiting for them (a flood, or steady traffic), `--sequential` sends them
// one after the other, each after the last one's answer. Then it waits for
// every answer and prints one JSON object: how many requests were answered
// once, how many never, how many results were stray or duplicate, the codes,
// and the latencies. Exit 0 when every request was answered exactly once.
// `--missions`: mission requests (the mission's visit points) instead.
// Used by load_test.py and by scripts/bench-load.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "convert.hpp"
#include "planning_client.hpp"
#include "service_main.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/planning/presets.hpp"

namespace uavplan {
namespace {

using Clock = std::chrono::steady_clock;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

int run(int argc, char** argv) {
  CLI::App app{"load_client"};
  dds::NodeOptions node;
  node.profile = UAVPLAN_DEFAULT_PROFILE;
  node.name = "load-client";
  std::string mission_file;
  int count = 1, particles = 20, iterations = 20, waypoints = 6, islands = 1;
  double over_s = 0, deadline_s = 10, wait_s = 120, queue_s = 0;
  std::uint64_t seed = 1;
  bool sequential = false, missions = false, repeat_first_visit = false;
  app.add_option("--domain", node.domain);
  app.add_option("--profile", node.profile);
  app.add_option("MISSION", mission_file)->required();
  app.add_option("--count", count)->check(CLI::Range(1, 100000));
  app.add_option("--over", over_s, "Seconds over which the requests go out");
  app.add_flag("--sequential", sequential, "One request after the other's answer");
  app.add_flag("--missions", missions, "Mission requests (of the mission's visit points), not plan requests");
  app.add_flag("--repeat-first-visit", repeat_first_visit,
               "With --missions: the first visit point once more under another id (what a file may not say)");
  app.add_option("--particles", particles);
  app.add_option("--iterations", iterations);
  app.add_option("--waypoints", waypoints);
  app.add_option("--islands", islands);
  app.add_option("--deadline", deadline_s);
  app.add_option("--seed", seed);
  app.add_option("--queue-wait", queue_s, "The longest a request may wait in the estimator's queue (0: its bound)");
  app.add_option("--wait", wait_s, "Seconds to wait for the answers after the last request went out");
  CLI11_PARSE(app, argc, argv);

  auto m = mission::load_mission_file(mission_file);
  // The options `uavplan plan` gives a mission that names none: its preset, else the default one.
  m.planner = planning::with_preset(m.planner, m.planner.preset.empty() ? planning::kDefaultPreset : m.planner.preset,
                                    m.planner.algorithm_given);
  m.planner.particles = particles;
  m.planner.iterations = iterations;
  m.planner.waypoints = waypoints;
  m.planner.islands = islands;
  m.planner.deadline_s = deadline_s;
  if (m.planner.migration.migrants >= particles) m.planner.migration.migrants = particles - 1;
  dds::PoolClient client(node);
  std::map<std::string, Clock::time_point> sent;
  using Answer = std::pair<msg::ErrorCode, std::string>;  // code, message
  std::map<std::string, Answer> answers;
  std::vector<double> latency_s;
  std::string why;
  const auto began = Clock::now();
  std::uint64_t first_sent_ms = 0, last_answer_ms = 0;  // wall clock: comparable across clients
  // Plan or mission results of `ids` that are here, waiting until one is or `until`.
  const auto collect = [&](const std::set<std::string>& ids, Clock::time_point until) {
    std::map<std::string, Answer> got;
    if (missions)
      for (const auto& [id, r] : client.collect_missions(ids, until)) got[id] = {r.code(), str(r.message())};
    else
      for (const auto& [id, r] : client.collect(ids, until)) got[id] = {r.code(), str(r.message())};
    return got;
  };
  const auto take = [&](const std::map<std::string, Answer>& got) {
    for (const auto& [id, r] : got) {
      answers.emplace(id, r);
      latency_s.push_back(std::chrono::duration<double>(Clock::now() - sent.at(id)).count());
      last_answer_ms = dds::now_ms();
    }
  };
  for (int i = 0; i < count; ++i) {
    m.planner.seed = seed + static_cast<std::uint64_t>(i);
    const auto request = client.request_for(m, {false, false, queue_s});
    const std::string id = str(request.request_id());
    if (over_s > 0)
      std::this_thread::sleep_until(
          began + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(over_s * i / count)));
    msg::MissionRequest mission_request;
    if (missions) {
      mission_request = dds::mission_request_from(m, request);
      if (repeat_first_visit && !mission_request.visits().empty()) {
        msg::VisitData again = mission_request.visits().front();
        again.id(str(again.id()) + "-again");
        mission_request.visits().push_back(again);
      }
    }
    if (!(missions ? client.submit_mission(mission_request, why) : client.submit(request, why))) break;
    sent[id] = Clock::now();
    if (first_sent_ms == 0) first_sent_ms = dds::now_ms();
    if (sequential) take(collect({id}, Clock::now() + std::chrono::seconds(static_cast<int>(wait_s))));
    // The answers that came meanwhile, timed now.
    std::set<std::string> open;
    for (const auto& [sent_id, at] : sent)
      if (!answers.count(sent_id)) open.insert(sent_id);
    if (!sequential && !open.empty()) take(collect(open, Clock::now()));
    if (sequential && (i + 1) % 100 == 0) {
      std::fprintf(stderr, "done %d\n", i + 1);
      std::fflush(stderr);
    }
  }
  const double send_s = std::chrono::duration<double>(Clock::now() - began).count();
  std::set<std::string> waiting;
  for (const auto& [id, at] : sent)
    if (!answers.count(id)) waiting.insert(id);
  // Each answer is timed when it is taken: collect them as they come.
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s));
  while (!waiting.empty() && Clock::now() < until) {
    const auto got = collect(waiting, std::min(until, Clock::now() + std::chrono::milliseconds(100)));
    take(got);
    for (const auto& [id, r] : got) waiting.erase(id);
  }
  // A second answer that comes late is a duplicate all the same: give it time to come.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::map<std::string, int> codes;
  std::set<std::string> busy_why, other_why;  // what the BUSY and the other refusals said, each once
  for (const auto& [id, r] : answers) {
    ++codes[dds::to_string(r.first)];
    if (r.first == msg::BUSY)
      busy_why.insert(r.second);
    else if (r.first != msg::NONE)
      other_why.insert(r.second);
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - began).count();
  const nlohmann::json out = {{"sent", sent.size()},
                              {"wanted", count},
                              {"answered", answers.size()},
                              {"unanswered", waiting.size()},
                              {"stray_or_duplicate", client.stray_results()},
                              {"codes", codes},
                              {"busy_why", busy_why},
                              {"other_why", other_why},
                              {"send_s", send_s},
                              {"total_s", total_s},
                              {"latency_p50_s", quantile(latency_s, 0.5)},
                              {"latency_p95_s", quantile(latency_s, 0.95)},
                              {"latencies_s", latency_s},
                              {"first_sent_ms", first_sent_ms},
                              {"last_answer_ms", last_answer_ms},
                              {"error", why}};
  std::printf("%s\n", out.dump().c_str());
  const bool once = static_cast<int>(sent.size()) == count && waiting.empty() && client.stray_results() == 0;
  return once ? 0 : 1;
}

}  // namespace
}  // namespace uavplan

// exit_process: no DDS goodbye (dds_node.hpp says why).
int main(int argc, char** argv) { uavplan::dds::exit_process(uavplan::run(argc, argv)); }
