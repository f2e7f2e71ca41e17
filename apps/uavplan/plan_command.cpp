#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>

#include <atomic>
#include <csignal>
#include <thread>

#include "commands.hpp"
#include "convert.hpp"
#include "flight_report.hpp"
#include "output_stage.hpp"
#include "planning_client.hpp"
#include "plots.hpp"
#include "progress_bar.hpp"
#include "report.hpp"
#include "run_identity.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/gis_layers.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/energy_optimum.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/planning_margin.hpp"
#include "uavplan/planning/presets.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/planning/selection.hpp"
#include "uavplan/planning/speed_choice.hpp"
#include "uavplan/planning/waypoint_acceptance.hpp"

namespace uavplan::cli {

namespace {

struct PlanArgs {
  std::string mission;
  std::optional<std::string> preset;
  std::optional<std::string> algorithm;
  std::optional<std::uint64_t> seed;
  std::optional<int> islands, particles, iterations, waypoints;
  std::vector<std::string> params;  // NAME=VALUE algorithm options
  bool energy_ignored = false;
  std::string out = "out";
  std::string via = "local";
  dds::NodeOptions node;
  int cancel_after_ms = 0;  // tests: cancel the request this long after sending it
  int requests = 1;         // with --via dds: this many at once, seeds seed .. seed + N - 1
  bool compare = false;     // RRT* at the same wall time: comparison.json
  bool force_unsafe = false;
  bool json = false;  // a machine-readable summary on stdout instead of the text
  std::optional<double> deadline_s;
};

// NAME=VALUE into the mission's planner.params; throws MissionError.
void apply_param(const std::string& text, mission::Mission& m) {
  const auto eq = text.find('=');
  double value = 0;
  std::size_t used = 0;
  try {
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument(text);
    value = std::stod(text.substr(eq + 1), &used);
  } catch (const std::exception&) {
    throw mission::MissionError("--param " + text + ": expected NAME=NUMBER");
  }
  if (used != text.size() - eq - 1 || !std::isfinite(value))
    throw mission::MissionError("--param " + text + ": expected NAME=NUMBER");
  m.planner.params[text.substr(0, eq)] = value;
}

void apply_overrides(const PlanArgs& a, mission::Mission& m) {
  // "default": leave the choice to the pool's latched default planner.
  if (a.algorithm) {
    m.planner.algorithm = *a.algorithm == "default" ? "" : *a.algorithm;
    m.planner.algorithm_given = true;
  }
  if (a.seed) m.planner.seed = *a.seed;
  if (a.islands) m.planner.islands = *a.islands;
  if (a.particles) m.planner.particles = *a.particles;
  if (a.iterations) m.planner.iterations = *a.iterations;
  if (a.waypoints) m.planner.waypoints = *a.waypoints;
  if (a.deadline_s) m.planner.deadline_s = *a.deadline_s;
  for (const auto& p : a.params) apply_param(p, m);
  // Through the pool, a plan that names no planner (no --algorithm or
  // --preset, no planner.algorithm or planner.preset in the mission) gets
  // the pool's default planner (set-default-planner, launch --preset): the
  // request carries neither, and the estimator fills them in.
  const bool named = a.preset || a.algorithm || m.planner.algorithm_given || !m.planner.preset.empty();
  if (a.via == "dds" && !named) {
    m.planner.algorithm.clear();
    m.planner.preset.clear();
  }
  // The preset last: the user's algorithm and options win over it.
  const std::string preset = a.preset.value_or(m.planner.preset.empty() ? planning::kDefaultPreset : m.planner.preset);
  if (!m.planner.algorithm.empty() && !planning::is_sampling_planner(m.planner.algorithm)) try {
      m.planner = planning::with_preset(m.planner, preset, m.planner.algorithm_given);
    } catch (const std::invalid_argument& e) {
      throw mission::MissionError(std::string("--preset: ") + e.what());
    }
  // waypoints: auto goes to the pool as a number; in this process plan_mission resolves it.
  // A request that leaves the planner to the pool is counted as the default
  // preset counts it (its planning margin bends the routes), so that it
  // equals in-process planning when the pool's default is that preset.
  if (m.planner.waypoints == 0 && a.via == "dds") {
    mission::Mission counted = m;
    if (counted.planner.algorithm.empty())
      counted.planner = planning::with_preset(counted.planner, planning::kDefaultPreset, false);
    m.planner.waypoints = planning::resolved_waypoints(counted);
  }
  if (m.planner.migration.migrants >= m.planner.particles) m.planner.migration.migrants = m.planner.particles - 1;
  if (const auto why = mission::planner_budget_problem(m.planner)) throw mission::MissionError("planner: " + *why);
}

// "8", or "auto: 12" for `waypoints: auto` (the count the routes gave).
std::string waypoint_count_text(const mission::Mission& m, const planning::PlanResult& r) {
  if (m.planner.waypoints > 0) return std::to_string(m.planner.waypoints);
  return "auto: " + std::to_string(r.path.size() >= 2 ? r.path.size() - 2 : 0);
}

// " (init_line=0.1, seed_routes=0.1)" or "".
std::string params_text(const std::map<std::string, double>& params) {
  std::string out;
  for (const auto& [k, v] : params) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", v);
    out += (out.empty() ? " (" : ", ") + k + "=" + value;
  }
  return out.empty() ? out : out + ")";
}

void print_summary(const mission::Mission& m, const planning::PlanResult& r, const std::string& out_dir,
                   const std::optional<std::string>& vehicle_file) {
  const auto& c = r.cost;
  std::string name = m.name.substr(0, 200);
  for (char& ch : name)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';  // no terminal control from a file
  std::printf("mission     %s\n", name.c_str());
  if (planning::is_sampling_planner(r.algorithm))
    std::printf("planner     %s (OMPL), first solution after %.3f s, seed %llu%s\n", r.algorithm.c_str(),
                r.time_to_first_solution_s, static_cast<unsigned long long>(r.seed),
                r.energy_ignored ? ", scored energy-ignored" : "");
  else if (r.algorithm == "optimum")
    std::printf("planner     optimum (tangent visibility graph), energy ignored\n");
  else
    std::printf("planner     %s%s%s, %d island(s) x %d particles x %d iterations, %s waypoints, seed %llu%s\n",
                m.planner.preset.empty() ? "" : ("preset " + m.planner.preset + ": ").c_str(), r.algorithm.c_str(),
                params_text(m.planner.params).c_str(), r.islands, m.planner.particles, m.planner.iterations,
                waypoint_count_text(m, r).c_str(), static_cast<unsigned long long>(r.seed),
                r.energy_ignored ? ", energy ignored" : "");
  std::printf("result      %s: %s, %s, %s, %s, %s, %s, %s (stop: %s)\n", c.flyable ? "flyable" : "NOT FLYABLE",
              c.feasible ? "feasible" : "NOT feasible", c.collision_free ? "collision-free" : "COLLIDES",
              c.above_terrain ? "above terrain" : "BELOW TERRAIN", c.within_band ? "within band" : "OUT OF BAND",
              c.inside_area ? "inside area" : "OUTSIDE AREA", c.within_limits ? "within limits" : "OVER THE LIMITS",
              c.within_battery ? "within battery" : "OVER THE BATTERY", optim::to_string(r.stop));
  std::printf("J_total     %.4f  (range %.3f + safe %.3f + task %.3f + area %.3f + energy %.3f)\n", c.J_total,
              c.J_range, c.J_safe, c.J_task, c.J_area, c.J_total - c.J_range - c.J_safe - c.J_task - c.J_area);
  const auto figure = [](double v, const char* fmt) {
    char text[48];
    std::snprintf(text, sizeof text, fmt, v);
    return std::isfinite(v) ? std::string(text) : std::string("-");
  };
  std::printf("length      %.2f m, flight time %s, energy %s J (%s %% of the battery), min clearance %s\n", c.length_m,
              figure(c.flight_time_s, "%.1f s").c_str(), figure(c.energy_J, "%.0f").c_str(),
              figure(c.battery_percent, "%.2f").c_str(), figure(c.min_clearance_m, "%.2f m").c_str());
  std::printf("search      %zu evaluations in %.3f s\n", r.evaluations, r.wall_time_s);
  const std::string vehicle = vehicle_file
                                  ? ", " + out_dir + "/" + *vehicle_file +
                                        (r.cost.flyable ? " (and mission.plan, mission.kml, mission-*.geojson)" : "")
                              : m.geo ? " (no vehicle file: the path is not flyable)"
                                      : " (no vehicle file: an ENU mission without area.origin)";
  std::printf("wrote       %s/result.json%s\n", out_dir.c_str(), vehicle.c_str());
}

// For a plan flown at one fixed speed (the momentum model, no speed range):
// what the best single speed would save, e.g. "at 12.5 m/s this path would
// use 57 % less energy". Nothing when the planner chose the speeds.
std::optional<std::string> best_speed_line(const mission::Mission& m, const planning::PlanResult& r) {
  if (m.vehicle.speed_range || r.path.size() < 2 || m.vehicle.energy.model != mission::EnergyModelKind::momentum)
    return std::nullopt;
  const cost::EnergyModel energy(m.vehicle, m.wind);
  const auto best = planning::best_single_speed(energy, r.path);
  if (!best || !(r.cost.energy_J > 0)) return std::nullopt;
  const double saving = 100 * (1 - best->energy_j / r.cost.energy_J);
  if (saving < 0.5) return std::nullopt;
  char text[256];
  std::snprintf(text, sizeof text,
                "flown at %.1f m/s; at %.1f m/s this path would use %.0f %% less energy (vehicle.speed_range_mps "
                "lets the planner choose)",
                m.vehicle.cruise_speed_mps, best->speed_mps, saving);
  return std::string(text);
}

// The plan, its energy-ignored twin and RRT* side by side, as `uavplan plan
// --compare` prints them.
void print_comparison(const planning::Comparison& c) {
  std::vector<const planning::PlanResult*> sides{&c.planned};
  if (c.energy_ignored) sides.push_back(&*c.energy_ignored);
  sides.push_back(&c.baseline);
  const auto row = [&](const char* name, auto&& cell) {
    std::printf("  %-20s", name);
    for (const auto* r : sides) std::printf(" %15s", cell(*r).c_str());
    std::printf("\n");
  };
  const auto fixed = [](double v, int digits) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", digits, v);
    return std::string(text);
  };
  const auto yes = [](bool v) { return std::string(v ? "yes" : "NO"); };
  std::printf("\ncomparison  RRT* with a %.3f s budget, seed %llu\n", c.budget_s,
              static_cast<unsigned long long>(c.planned.seed));
  row("", [&](const auto& r) { return &r == &*c.energy_ignored ? std::string("energy-ignored") : r.algorithm; });
  row("J_total", [&](const auto& r) { return fixed(r.cost.J_total, 4); });
  row("length_m", [&](const auto& r) { return fixed(r.cost.length_m, 2); });
  row("energy_J", [&](const auto& r) { return fixed(r.cost.energy_J, 0); });
  row("feasible", [&](const auto& r) { return yes(r.cost.feasible); });
  row("collision_free", [&](const auto& r) { return yes(r.cost.collision_free); });
  row("min clearance (m)", [&](const auto& r) { return fixed(r.cost.min_clearance_m, 2); });
  row("planning time (s)", [&](const auto& r) { return fixed(r.wall_time_s, 3); });
  row("first solution (s)", [&](const auto& r) {
    return r.time_to_first_solution_s >= 0 ? fixed(r.time_to_first_solution_s, 4) : std::string("-");
  });
  if (c.energy_ignored) {
    const double saving = planning::energy_saving_percent(c);
    std::printf("energy      the plan uses %.2f %% %s energy than the energy-ignored plan\n", std::abs(saving),
                saving >= 0 ? "less" : "more");
  }
  std::printf("            (J_total: the cost model %s)\n",
              c.planned.energy_ignored ? "with p_energy = 0, as planned" : "in full, energy term included");
}

std::atomic<bool> g_cancel{false};
bool g_json_printed = false;  // --json: the summary object is out

// --json: a run that ended before its outputs (bad input, no route, a
// system error) still prints one object, with the exit code; why is on stderr.
int with_json_summary(const PlanArgs& args, int code) {
  if (args.json && !g_json_printed)
    std::printf("%s\n", nlohmann::json{{"exit_code", code}, {"outputs_written", false}}.dump(2).c_str());
  return code;
}
extern "C" void on_interrupt(int) { g_cancel.store(true); }

// The exit code a request's error code means to the caller.
int exit_code_for(msg::ErrorCode code) {
  switch (code) {
    case msg::NONE:
      return kSuccess;
    case msg::NO_VALID_PATH:
      return kNoFeasiblePath;
    case msg::INVALID_REQUEST:
    case msg::START_OUTSIDE_MAP:
    case msg::GOAL_OUTSIDE_MAP:
    case msg::START_OCCUPIED:
    case msg::GOAL_OCCUPIED:
    case msg::INVALID_PLANNER:
      return kBadInput;
    case msg::CANCELED:
      return kCanceled;
    default:
      return kSystemError;  // NO_WORLD, NO_PLANNERS, TIMEOUT
  }
}

// The comparator's report as a core Comparison; nullopt (said why) when it
// has none for us.
std::optional<planning::Comparison> await_comparison(dds::PoolClient& client, const msg::PlanResult& r,
                                                     const mission::Mission& m, const planning::PlanResult& planned) {
  const auto wait = std::chrono::duration<double>(m.planner.deadline_s) + std::chrono::seconds(15);
  const auto report =
      client.comparison(str(r.request_id()), std::chrono::duration_cast<std::chrono::milliseconds>(wait));
  if (!report) {
    std::fprintf(stderr, "uavplan: no comparison report came (is uavplan-comparator still running?)\n");
    return std::nullopt;
  }
  if (report->code() != msg::NONE) {
    std::fprintf(stderr, "uavplan: comparison: %s: %s\n", dds::to_string(report->code()),
                 str(report->message()).c_str());
    return std::nullopt;
  }
  planning::Comparison c{planned, dds::plan_result_from_figures(report->baseline()), report->budget_s(), std::nullopt};
  c.baseline.seed = report->seed();
  c.baseline.energy_ignored = planned.energy_ignored;
  return c;
}

// The energy-ignored twin of a plan through the pool; nullopt (said why) if
// the pool gave none.
std::optional<planning::PlanResult> plan_energy_ignored_via_dds(dds::PoolClient& client, const mission::Mission& m) {
  const auto twin = client.plan(m, {true, false}, {}, g_cancel).result;
  if (twin.code() != msg::NONE && twin.code() != msg::NO_VALID_PATH) {
    std::fprintf(stderr, "uavplan: the energy-ignored plan: %s: %s\n", dds::to_string(twin.code()),
                 str(twin.message()).c_str());
    return std::nullopt;
  }
  auto r = dds::plan_result_from_msg(twin);
  r.energy_ignored = true;
  planning::score_energy_aware(m, r);  // comparable with the other columns
  return r;
}

// --algorithm default left the choice to the pool: record what it ran (the
// preset's options included), so that result.json reproduces in process.
void record_pool_choice(const msg::PlanResult& r, mission::Mission& m) {
  if (!m.planner.algorithm.empty()) return;
  m.planner.algorithm = str(r.algorithm());
  if (!str(r.preset()).empty()) m.planner = planning::with_preset(m.planner, str(r.preset()), true);
}

// Plans through the running services; fills `result` when a path came back,
// and `comparison` when --compare got one.
int plan_via_dds(const PlanArgs& args, mission::Mission& m, planning::PlanResult& result,
                 std::optional<planning::Comparison>& comparison, std::string& planned_by) {
  dds::PoolClient client(args.node);
  if (args.compare && !client.wait_for_service("comparator", std::chrono::seconds(3))) {
    std::fprintf(stderr, "uavplan: --compare: no uavplan-comparator is running on domain %d\n", args.node.domain);
    return kSystemError;
  }
  ProgressBar bar(m.planner.algorithm.empty() ? "pool default" : m.planner.algorithm, m.planner.iterations);
  std::signal(SIGINT, on_interrupt);  // Ctrl-C cancels the request rather than killing the client
  std::thread canceller;
  if (args.cancel_after_ms > 0)
    canceller = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(args.cancel_after_ms));
      g_cancel.store(true);
    });
  const auto sent = std::chrono::steady_clock::now();
  const auto outcome = client.plan(
      m, {args.energy_ignored, args.compare}, [&](int t, int, double best) { bar.update(t, best); }, g_cancel);
  if (canceller.joinable()) canceller.join();
  bar.finish();
  const auto& r = outcome.result;
  if (r.code() != msg::NONE && r.code() != msg::NO_VALID_PATH) {
    std::fprintf(stderr, "uavplan: %s: %s\n", dds::to_string(r.code()), str(r.message()).c_str());
    if (r.code() == msg::CANCELED)
      std::fprintf(stderr, "uavplan: canceled %.0f ms after the request\n",
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count() -
                       args.cancel_after_ms);
    return exit_code_for(r.code());
  }
  result = dds::plan_result_from_msg(r);
  result.energy_ignored = args.energy_ignored;
  record_pool_choice(r, m);
  char served[320];
  std::snprintf(served, sizeof served, "%s island %u (world v%llu%s)", str(r.member_id()).c_str(), r.island(),
                static_cast<unsigned long long>(outcome.world_version), outcome.pushed_world ? ", pushed" : "");
  planned_by = std::string("the planner pool over DDS (domain ") + std::to_string(args.node.domain) + "): " + served;
  if (!args.json) std::printf("served by   %s\n", served);
  if (args.compare) {
    comparison = await_comparison(client, r, m, result);
    if (!comparison) return kSystemError;
    // After RRT* has run, so that the two do not share the cores.
    if (!args.energy_ignored) comparison->energy_ignored = plan_energy_ignored_via_dds(client, m);
  }
  return kSuccess;
}

// --requests N: N requests at once from one client, each with its own seed;
// outputs in DIR/request-I/. Prints one line per request and a tally.
int plan_many_via_dds(const PlanArgs& args, const mission::Mission& m) {
  dds::PoolClient client(args.node);
  std::vector<dds::PlanOutcome> outcomes(static_cast<std::size_t>(args.requests));
  std::vector<std::thread> threads;
  std::atomic<bool> never{false};
  for (int i = 0; i < args.requests; ++i)
    threads.emplace_back([&, i] {
      mission::Mission mi = m;
      mi.planner.seed += static_cast<std::uint64_t>(i);
      outcomes[static_cast<std::size_t>(i)] = client.plan(mi, {args.energy_ignored, false}, {}, never);
    });
  for (auto& t : threads) t.join();
  int worst = kSuccess, answered = 0;
  for (int i = 0; i < args.requests; ++i) {
    const auto& r = outcomes[static_cast<std::size_t>(i)].result;
    answered += r.code() != msg::TIMEOUT;
    std::printf("request %d %s %s %.4f\n", i, str(r.request_id()).c_str(), dds::to_string(r.code()),
                r.cost().J_total());
    worst = std::max(worst, exit_code_for(r.code()));
    if (r.code() == msg::NONE || r.code() == msg::NO_VALID_PATH) {
      mission::Mission mi = m;
      mi.planner.seed += static_cast<std::uint64_t>(i);
      const std::string dir = args.out + "/request-" + std::to_string(i);
      std::filesystem::create_directories(dir);
      io::write_file_atomically(dir + "/result.json",
                                io::plan_result_to_json(mi, dds::plan_result_from_msg(r)).dump(2) + "\n");
    }
  }
  std::printf("requests %d, answered %d, stray or duplicate results %d\n", args.requests, answered,
              client.stray_results());
  return client.stray_results() > 0 ? kSystemError : worst;
}

// The files `plan` owns in its out folder: each plan removes the ones it
// does not write again, and nothing else.
const std::set<std::string> kOwnedOutputs{"result.json",
                                          "comparison.json",
                                          "mission.waypoints",
                                          "mission.UNSAFE-NOT-FLYABLE.waypoints",
                                          "mission-field.geojson",
                                          "mission-trees.geojson",
                                          "mission-path.geojson",
                                          "mission-waypoints.geojson",
                                          "top-view.png",
                                          "top-view.svg",
                                          "altitude.png",
                                          "altitude.svg",
                                          "power.png",
                                          "power.svg",
                                          "plot-data"};

// What the text summary prints after the files are in place.
void print_outcome(const PlanArgs& args, const mission::Mission& m, const planning::PlanResult& result,
                   const std::optional<std::string>& vehicle_file, int merged, const std::vector<std::string>& problems,
                   const std::optional<planning::Comparison>& comparison,
                   const std::vector<PlotFailure>& plot_failures) {
  print_summary(m, result, args.out, vehicle_file);
  if (const auto line = best_speed_line(m, result)) std::printf("speed       %s\n", line->c_str());
  if (merged > 0)
    std::printf("merged      %d waypoint(s) closer than vehicle.wp_radius_m (%.2f m) to their neighbour\n", merged,
                m.vehicle.wp_radius_m);
  for (const auto& w : flight_warnings(m, result.path, result.cost)) std::printf("warning     %s\n", w.c_str());
  for (const auto& p : problems) std::printf("NOT FLYABLE %s\n", p.c_str());
  if (comparison) {
    print_comparison(*comparison);
    std::printf("wrote       %s/comparison.json\n", args.out.c_str());
  }
  for (const auto& f : plot_failures) std::printf("PLOT FAILED %s: %s\n", f.plot.c_str(), f.reason.c_str());
  if (plot_failures.size() < std::size(kPathPlotNames))
    std::printf("plots       %s/top-view, altitude, power (.png, .svg)\n", args.out.c_str());
  std::printf("report      %s/report.html (summary, checks, plots, files: read it before you fly)\n", args.out.c_str());
}

// The summary for --json: one object on stdout, for scripts.
nlohmann::json outcome_json(const PlanArgs& args, const mission::Mission& m, const planning::PlanResult& result,
                            const RunIdentity& id, const std::optional<std::string>& vehicle_file, int merged,
                            const std::vector<CheckFinding>& findings, const std::set<std::string>& files,
                            const std::vector<PlotFailure>& plot_failures,
                            const std::optional<planning::Comparison>& comparison) {
  nlohmann::json j;
  j["uavplan"] = id.version;
  j["mission"] = m.name;
  j["mission_file"] = id.mission_file;
  j["mission_sha256"] = id.mission_sha256;
  j["planned_by"] = id.planned_by;
  j["out"] = args.out;
  j["preset"] = m.planner.preset.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.planner.preset);
  j["algorithm"] = result.algorithm;
  j["params"] = m.planner.params;
  j["seed"] = result.seed;
  j["energy_ignored"] = result.energy_ignored;
  j["cost"] = io::breakdown_to_json(result.cost);
  j["flyable"] = result.cost.flyable;
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& f : findings) problems.push_back({{"check", f.check}, {"where", f.where}});
  j["problems"] = problems;
  j["warnings"] = flight_warnings(m, result.path, result.cost);
  j["merged_waypoints"] = merged;
  j["vehicle_file"] = vehicle_file ? nlohmann::json(*vehicle_file) : nlohmann::json(nullptr);
  j["files"] = files;
  nlohmann::json failed = nlohmann::json::array();
  for (const auto& f : plot_failures) failed.push_back({{"plot", f.plot}, {"reason", f.reason}});
  j["plots_failed"] = failed;
  if (comparison) j["comparison"] = planning::comparison_to_json(m, *comparison);
  return j;
}

// Writes result.json, the vehicle file (only for a flyable path, unless
// --force-unsafe), the GCS and GIS formats (flyable only), comparison.json,
// the plots and report.html, all at once (OutputStage). A plot that fails is
// said in the summary and the report, and the exit code is 4 (the other
// files are written).
int write_plan_outputs(const PlanArgs& args, const mission::Mission& m, planning::PlanResult& result,
                       std::optional<planning::Comparison>& comparison, int comparison_failed, const RunIdentity& id) {
  // The planner scored the path as flown (waypoints inside the acceptance
  // radius merged); a path from the services is merged again here, where it
  // lands, and every check runs again on what is left.
  auto accepted = planning::merge_within_acceptance(result.path, m.vehicle.wp_radius_m);
  if (accepted.merged > 0) {
    result.path = std::move(accepted.path);
    const cost::CostModel cost(m, result.energy_ignored ? 0.0 : m.weights.energy);
    result.speeds = planning::optimise_speeds(cost, result.path);
    result.cost = cost.breakdown(result.path, result.speeds);
    result.merged_waypoints += accepted.merged;
    if (comparison) comparison->planned = result;  // compare what is flown
  }
  const int merged = result.merged_waypoints;
  const bool flyable = result.cost.flyable;
  const auto findings = check_findings(m, result.path, result.cost);
  const auto problems = flyability_problems(m, result.path, result.cost);
  std::optional<std::string> vehicle_file;
  if (m.geo && (flyable || args.force_unsafe))
    vehicle_file = flyable ? "mission.waypoints" : "mission.UNSAFE-NOT-FLYABLE.waypoints";
  std::vector<PlotFailure> plot_failures;
  std::set<std::string> files;
  try {
    OutputStage stage(args.out);
    stage.write("result.json", io::plan_result_to_json(m, result).dump(2) + "\n");
    if (vehicle_file) stage.write(*vehicle_file, io::to_qgc_wpl(m, result.path, result.cost.speeds_mps));
    if (vehicle_file && flyable) {  // the GCS and GIS formats, for a flyable plan only
      stage.write("mission.plan", io::to_qgc_plan(m, result.path, result.cost.speeds_mps, result.cost.leg_time_s));
      stage.write("mission.kml", io::to_kml(m, result.path));
      for (const auto& layer : io::to_geojson_layers(m, result.path)) stage.write(layer.name, layer.text);
    }
    if (comparison) stage.write("comparison.json", planning::comparison_to_json(m, *comparison).dump(2) + "\n");
    const std::string plan_label =
        result.algorithm.empty() ? "planned path" : "planned path (" + result.algorithm + ")";
    std::vector<PlottedPath> plotted{{plan_label, result.path, result.speeds}};
    if (comparison && comparison->energy_ignored)
      plotted.push_back({"energy-ignored", comparison->energy_ignored->path, comparison->energy_ignored->speeds});
    if (comparison && !comparison->baseline.path.empty())
      plotted.push_back({"rrtstar (same wall time)", comparison->baseline.path, comparison->baseline.speeds});
    plot_failures = write_path_plots(stage.dir(), m, plotted);
    files = stage.names();
    files.insert("report.html");
    stage.write("report.html", render_report_html({m,
                                                   result,
                                                   id,
                                                   findings,
                                                   flight_warnings(m, result.path, result.cost),
                                                   {files.begin(), files.end()},
                                                   plot_failures,
                                                   stage.dir(),
                                                   vehicle_file,
                                                   merged,
                                                   best_speed_line(m, result)}));
    stage.commit(kOwnedOutputs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    return kBadInput;
  }
  for (const auto& p : problems) std::fprintf(stderr, "uavplan: not flyable: %s\n", p.c_str());
  if (!flyable && m.geo && !args.force_unsafe)
    std::fprintf(stderr, "uavplan: no vehicle file written (--force-unsafe writes one under a name that says so)\n");
  for (const auto& f : plot_failures)
    std::fprintf(stderr, "uavplan: no plot %s: %s\n", f.plot.c_str(), f.reason.c_str());
  int code = flyable ? kSuccess : kNoFeasiblePath;
  if (code == kSuccess && comparison_failed != kSuccess) code = comparison_failed;
  if (code == kSuccess && !plot_failures.empty()) code = kSystemError;
  if (args.json) {
    auto j = outcome_json(args, m, result, id, vehicle_file, merged, findings, files, plot_failures, comparison);
    j["exit_code"] = code;
    j["outputs_written"] = true;
    std::printf("%s\n", j.dump(2).c_str());
    g_json_printed = true;
  } else {
    print_outcome(args, m, result, vehicle_file, merged, problems, comparison, plot_failures);
  }
  return code;
}

// Loads the mission file once: the bytes the plan is made from are the
// bytes the report's SHA-256 is of.
mission::Mission load_identified(const std::string& file, RunIdentity& id) {
  const std::string text = mission::read_regular_file(file, mission::limits::kMaxMissionFileBytes);
  id = identify_run(file, text);
  return mission::load_mission_text(text, file);
}

int run_plan(const PlanArgs& args) {
  mission::Mission m;
  RunIdentity id;
  try {
    m = load_identified(args.mission, id);
    apply_overrides(args, m);
  } catch (const mission::MissionError& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    return kBadInput;
  }
  if (m.planner.algorithm.empty() && args.via != "dds") {
    std::fprintf(stderr, "uavplan: --algorithm default needs --via dds (the pool keeps the default)\n");
    return kBadInput;
  }
  if (planning::is_sampling_planner(m.planner.algorithm) && args.via == "dds") {
    std::fprintf(stderr, "uavplan: rrtstar runs in this process (or in the comparator), not in the planner pool\n");
    return kBadInput;
  }
  if (!m.planner.algorithm.empty() && !planning::is_sampling_planner(m.planner.algorithm) &&
      !optim::find_algorithm(m.planner.algorithm)) {
    std::string names;
    for (const auto& n : optim::algorithm_names()) names += n + ", ";
    std::fprintf(stderr,
                 "uavplan: --algorithm: unknown algorithm '%s'; expected one of %srrtstar, informed-rrtstar, bitstar\n",
                 m.planner.algorithm.c_str(), names.c_str());
    return kBadInput;
  }

  // No swarm can find what does not exist: say so at once (plan_mission
  // finds out itself when it computes the routes anyway).
  if (!planning::is_sampling_planner(m.planner.algorithm) && (args.via == "dds" || !planning::needs_routes(m)))
    if (const auto why = planning::no_route_reason(m)) {
      std::fprintf(stderr, "uavplan: %s\n", why->c_str());
      return kNoFeasiblePath;
    }

  if (args.via == "dds" && args.requests > 1) return exit_code_of([&] { return plan_many_via_dds(args, m); });

  planning::PlanResult result;
  std::optional<planning::Comparison> comparison;
  int comparison_failed = kSuccess;  // the plan stands; the exit code says the comparison did not
  try {
    if (args.via == "dds") {
      int code = plan_via_dds(args, m, result, comparison, id.planned_by);
      if (code != kSuccess && result.path.empty()) return code;
      if (!result.cost.flyable && planning::planning_margin_m(m) > 0) {
        // As in one process: again at the hard radius, the better result.
        planning::PlanResult hard;
        std::optional<planning::Comparison> hard_comparison;
        mission::Mission hard_mission = planning::without_margin(m);
        const int hard_code = plan_via_dds(args, hard_mission, hard, hard_comparison, id.planned_by);
        const std::vector<planning::ScoredPath> both{{0, result.path, result.cost, result.speeds},
                                                     {1, hard.path, hard.cost, hard.speeds}};
        if (!hard.path.empty() && planning::select_best(both) == 1) {
          result = std::move(hard);
          result.margin_dropped = true;
          comparison = std::move(hard_comparison);
          code = hard_code;
        }
      }
      comparison_failed = code;
    } else {
      ProgressBar bar(m.planner.algorithm, m.planner.iterations);
      const optim::Termination termination(
          optim::Termination::Clock::now() +
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(m.planner.deadline_s)));
      result = planning::plan_mission(m, {args.energy_ignored}, termination,
                                      [&](int t, double best) { bar.update(t, best); });
      bar.finish();
      if (args.compare) {
        comparison = planning::compare_with_rrtstar(m, result, planning::baseline_budget(m, result, std::nullopt));
        if (!args.energy_ignored) comparison->energy_ignored = planning::plan_energy_ignored_twin(m, termination);
      }
    }
  } catch (const planning::NoRouteError& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    return kNoFeasiblePath;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    return kBadInput;
  }

  return write_plan_outputs(args, m, result, comparison, comparison_failed, id);
}

// The least energy to fly the mission (planning/energy_optimum.hpp): the
// reference the energy-aware plan is measured against, where it applies.
void print_energy_optimum(const mission::Mission& m) {
  const auto e = planning::energy_optimum(m);
  if (!e) {
    std::printf(
        "energy      no energy optimum here (it needs the momentum model, flat terrain and start and goal "
        "at one height above it)\n");
    return;
  }
  const auto& best = e->best();
  const auto [slow, fast] = best.speeds.empty() ? std::pair{m.vehicle.cruise_speed_mps, m.vehicle.cruise_speed_mps}
                                                : std::pair{*std::min_element(best.speeds.begin(), best.speeds.end()),
                                                            *std::max_element(best.speeds.begin(), best.speeds.end())};
  std::printf(
      "energy      %.1f J at least: a %.2f m route at %.1f-%.1f m/s, ramps included (K = %d points per "
      "tree, %zu refinements)\n",
      best.flown_energy_j, best.length_m, slow, fast, best.points_per_circle, e->steps.size());
}

// `uavplan optimum`: the exact energy-ignored optimum on flat terrain (the
// tangent visibility graph), its length, and its path written like a plan.
int run_optimum(const PlanArgs& args) {
  mission::Mission m;
  RunIdentity id;
  try {
    m = load_identified(args.mission, id);
  } catch (const mission::MissionError& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    return kBadInput;
  }
  planning::RouteOptions exact;
  exact.count = 1;
  exact.margin_m = 0;
  exact.full_graph_limit = 3000;  // beyond: the corridor method, near-optimal (said below)
  const auto began = std::chrono::steady_clock::now();
  const auto best = planning::reference_routes(m, exact);
  if (best.empty()) {
    std::fprintf(stderr, "uavplan: %s\n", planning::no_route_reason(m).value_or("no route exists").c_str());
    return kNoFeasiblePath;
  }
  // The path a vehicle is given keeps the warning clearance: one on the
  // circles touches them, and one a centimetre off them has corners closer
  // than the autopilot's acceptance radius.
  planning::RouteOptions near = exact;
  near.margin_m = std::max(0.01, m.vehicle.warn_clearance_m);
  const auto flyable = planning::reference_routes(m, near);
  planning::PlanResult r;
  r.algorithm = "optimum";
  r.energy_ignored = true;
  r.path = flyable.empty() ? best.front().polyline : flyable.front().polyline;
  r.cost = cost::CostModel(m, 0.0).breakdown(r.path);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  const bool flat = m.world.terrain.is_flat() && std::abs(m.start.z() - m.goal.z()) < 1e-9;
  if (!args.json) {
    std::printf("optimum     %.6f m around the obstacles (r + r_safe), start to goal%s%s\n", best.front().length_2d_m,
                flat ? "" : " (horizontal length: the terrain is not flat or start and goal differ in height)",
                best.front().exact ? "" : " (near-optimal: over 3000 obstacles, the exact graph of a corridor)");
    // The route was laid near.margin_m outside the circles; its straight
    // chords cut the arcs, so the clearance the checks measure is less.
    std::printf(
        "path        %zu points, %.4f m as flown, routed %.2f m outside the circles (vehicle.warn_clearance_m); "
        "its corners cut the arcs, so its clearance is %.2f m\n",
        r.path.size(), r.cost.length_m, near.margin_m, r.cost.min_clearance_m);
    print_energy_optimum(m);
  }
  PlanArgs out = args;
  std::optional<planning::Comparison> none;
  id.planned_by = "this process (uavplan optimum: the tangent visibility graph)";
  return write_plan_outputs(out, m, r, none, kSuccess, id);
}

// Every name --algorithm takes, from the registry: the swarms and OMPL's planners.
std::string algorithm_help() {
  std::string names;
  for (const auto& n : optim::algorithm_names()) names += n + " | ";
  return names + planning::kRrtStar + " | " + planning::kInformedRrtStar + " | " + planning::kBitStar +
         " (OMPL, in this process), or 'default' (the pool's default planner, with --via dds; also what a plan "
         "through the pool gets when neither the mission nor the command line names a planner)";
}

}  // namespace

Action add_optimum_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "optimum", "The exact shortest path around the obstacles (energy-ignored, flat terrain): length, path and files");
  cmd->add_option("MISSION", args->mission, "Mission file (YAML, see docs/mission-file.md)")->required();
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_flag("--json", args->json, "Print the summary as one JSON object on stdout");
  return [args] { return with_json_summary(*args, run_optimum(*args)); };
}

Action add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd =
      app.add_subcommand("plan",
                         "Plan a mission (in this process, or --via dds through the services) and write its files: "
                         "result.json, mission.waypoints, mission.plan, KML, GeoJSON, plots, report.html");
  cmd->add_option("MISSION", args->mission, "Mission file (YAML, see docs/mission-file.md)")->required();
  cmd->add_option("--preset", args->preset,
                  "Named algorithm + options: default (the best measured; used when none is named) | paper (the "
                  "paper's GEPSO exactly, for reproduction)");
  cmd->add_option("--algorithm", args->algorithm, algorithm_help());
  cmd->add_option("--seed", args->seed, "Random seed, 0 or more (default: the mission's)")
      ->check(CLI::Range(static_cast<std::uint64_t>(0), static_cast<std::uint64_t>(1) << 52));
  cmd->add_option("--islands", args->islands, "Number of islands")->check(CLI::Range(1, 256));
  cmd->add_option("--particles", args->particles, "Particles per island")->check(CLI::Range(2, 10000));
  cmd->add_option("--iterations", args->iterations, "Iterations")->check(CLI::Range(1, 1000000));
  cmd->add_option("--waypoints", args->waypoints, "Inner waypoints N, 1..64, or 0 for auto (from the reference routes)")
      ->check(CLI::Range(0, 64));
  cmd->add_option("--param", args->params, "Algorithm option NAME=VALUE (repeatable), e.g. refine_evals=2000");
  cmd->add_flag("--energy-ignored", args->energy_ignored, "Plan with p_energy = 0 (energy still reported)");
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_option("--via", args->via, "local: plan in this process; dds: through the running services")
      ->check(CLI::IsMember({"local", "dds"}))
      ->capture_default_str();
  args->node.profile = UAVPLAN_DEFAULT_PROFILE;
  args->node.name = "uavplan-client";
  cmd->add_option("--domain", args->node.domain, "DDS domain id (with --via dds)")->check(CLI::Range(0, 232));
  cmd->add_option("--profile", args->node.profile, "Fast DDS XML profile (with --via dds)")->capture_default_str();
  cmd->add_option("--cancel-after-ms", args->cancel_after_ms, "Cancel the request after this many ms (for tests)");
  cmd->add_flag("--compare", args->compare,
                "Also run OMPL RRT* at the same wall time (with --via dds: by uavplan-comparator) and the "
                "same plan energy-ignored; prints them side by side and writes comparison.json");
  cmd->add_flag("--force-unsafe", args->force_unsafe,
                "Write the vehicle file even for a path that is not flyable, as mission.UNSAFE-NOT-FLYABLE.waypoints");
  cmd->add_flag("--json", args->json,
                "Print the summary as one JSON object on stdout (files, checks, costs, problems, exit code)");
  cmd->add_option("--deadline", args->deadline_s,
                  "Planning deadline in seconds (default: the mission's planner.deadline_s)")
      ->check(CLI::Range(0.001, 86400.0));
  cmd->add_option("--requests", args->requests, "With --via dds: send N requests at once (seeds seed..seed+N-1)")
      ->check(CLI::Range(1, 100));
  return [args] { return with_json_summary(*args, run_plan(*args)); };
}

}  // namespace uavplan::cli
