#pragma once
// `uavplan plan` and `uavplan optimum`, split by concept: the arguments and
// what the parts share (here), the summary and the files written
// (plan_outputs.cpp), planning through the DDS pool (plan_via_dds.cpp), the
// exact optimum (optimum_command.cpp), and the command itself
// (plan_command.cpp).
#include <atomic>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning_client.hpp"
#include "plots.hpp"
#include "run_identity.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/mission_legs.hpp"
#include "uavplan/planning/planner.hpp"

namespace uavplan::cli {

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
  bool compare = false;     // the OMPL planners at the same wall time: comparison.json
  bool force_unsafe = false;
  bool json = false;  // a machine-readable summary on stdout instead of the text
  std::optional<double> deadline_s;
  double max_queue_s = 0;  // with --via dds: the longest the request may wait for admission (0: the estimator's)
};

/// Set by SIGINT: a plan through the pool is canceled.
extern std::atomic<bool> g_cancel;
/// The SIGINT handler that sets g_cancel.
extern "C" void on_interrupt(int);
/// --json: the summary object is out.
extern bool g_json_printed;
/// The outputs of this run are in --out (write_plan_outputs committed them).
extern bool g_outputs_committed;
/// This run's commit was refused for what --out holds: --out is left as it was.
extern bool g_outputs_refused;
/// A run's outputs not committed (`e` says why, on stderr): kBadInput.
int outputs_not_written(const std::exception& e);

/// The end of `plan` and `optimum`: a run that ended before its outputs
/// still prints one object with --json, and sets the earlier run's outputs
/// in --out aside (output_stage.hpp retire_outputs), so that no vehicle file
/// of another plan stands beside this failure (issue 28); but a commit
/// refused for what --out holds leaves it as it was (it says nothing moved).
int with_json_summary(const PlanArgs& args, int code);

/// --json: what every summary object says of the run (who planned what
/// from which file, the files written, the plots that failed), and the
/// object printed as the one line of stdout, with the exit code.
nlohmann::json run_json(const PlanArgs& args, const mission::Mission& m, const RunIdentity& id,
                        const std::set<std::string>& files, const std::vector<PlotFailure>& plot_failures);
void print_json_outcome(nlohmann::json j, int code);

/// The files `plan` and `optimum` own in their out folder.
const std::set<std::string>& owned_outputs();

/// The files a run reads that no output may replace: the mission file and
/// the terrain and geodata files it names.
std::vector<std::string> run_inputs(const PlanArgs& args, const mission::Mission& m);

/// Loads the mission file once: the bytes planned are the bytes hashed.
mission::Mission load_identified(const std::string& file, RunIdentity& id);

/// The summary line for a swarm's best at a speed the planner may choose.
std::optional<std::string> best_speed_line(const mission::Mission& m, const planning::PlanResult& r);

/// Writes every output of a plan (plan_outputs.cpp) and prints its summary.
int write_plan_outputs(const PlanArgs& args, const mission::Mission& m, planning::PlanResult& result,
                       std::optional<planning::Comparison>& comparison, int comparison_failed, const RunIdentity& id);

/// `optimum` for a mission of several legs: the exact shortest tour (optimum_legs.cpp).
int run_optimum_legs(const PlanArgs& args, const mission::Mission& m);

/// A mission of several legs (visit points): planned (plan_legs.cpp),
/// written and summarised (legs_outputs.cpp); `id` gets who planned it.
int plan_mission_legs(const PlanArgs& args, const mission::Mission& m, RunIdentity& id);
int write_legs_outputs(const PlanArgs& args, const mission::Mission& m, const planning::MissionPlan& plan,
                       const RunIdentity& id);

/// The exit code a request's error code means (plan_via_dds.cpp): the one mapping.
int exit_code_for(msg::ErrorCode code);
/// Why an answer from the services may not hold against this mission, the
/// likely cause first: `world_note` (the world model serves another world of
/// the mission's name), else a participant that is not a uavplan service.
std::string likely_cause(const PlanArgs& args, const std::string& world_note);

/// A plan through the DDS pool (plan_via_dds.cpp); `m` gets the pool's choice of planner.
int plan_via_dds(const PlanArgs& args, mission::Mission& m, planning::PlanResult& result,
                 std::optional<planning::Comparison>& comparison, std::string& planned_by);
/// --requests N: N plans through the pool at once.
int plan_many_via_dds(const PlanArgs& args, const mission::Mission& m);

}  // namespace uavplan::cli
