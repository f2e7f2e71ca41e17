#pragma once
// A plan against OMPL's RRT*, informed RRT* and BIT* at equal wall time, in
// the world and with the plan's margin: what the comparator service and
// `uavplan plan --compare` report.
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "uavplan/planning/planner.hpp"

namespace uavplan::planning {

/// The OMPL planners a comparison runs, in the order it reports them: RRT*
/// (the baseline of old, comparison.json's "baseline") and the stronger
/// asymptotically optimal ones `bench` also runs (issue 29).
inline constexpr std::array<const char*, 3> kBaselineAlgorithms{kRrtStar, kInformedRrtStar, kBitStar};

/// One OMPL planner's side of a comparison.
struct Baseline {
  PlanResult world;  ///< planned and scored in the real world
  /// Planned at the same budget in the world the plan searched (the trees
  /// wider by Comparison::margin_m) and scored in the real one: like for
  /// like in clearance (issue 29). Only where margin_m > 0.
  std::optional<PlanResult> with_margin;
};

struct Comparison {
  PlanResult planned;  ///< the swarm's (or the pool's) result
  /// One per kBaselineAlgorithms, in that order, each scored by the same cost
  /// model; [0] is RRT*. A report from an older comparator carries RRT* alone.
  std::vector<Baseline> baselines = std::vector<Baseline>(1);
  double budget_s = 0;  ///< each OMPL run's wall-clock budget
  /// The same planner, settings and seed as `planned` with p_energy = 0,
  /// when `planned` is energy-aware: the paper's energy comparison.
  std::optional<PlanResult> energy_ignored;
  /// The planning margin `planned` kept (planning_margin.hpp); 0: none.
  double margin_m = 0;

  /// RRT* in the real world (baselines[0]); a comparison always has it.
  const PlanResult& rrtstar() const { return baselines.at(0).world; }
  PlanResult& rrtstar() { return baselines.at(0).world; }
};

/// Plans `mission` as `planned` was, but with p_energy = 0, and scores the
/// path with the full cost model, so that its J_total compares with the
/// others.
PlanResult plan_energy_ignored_twin(const mission::Mission& mission, const optim::Termination& termination = {});

/// Scores `result`'s path with the full (energy-aware) cost model.
void score_energy_aware(const mission::Mission& mission, PlanResult& result);

/// (E_ignored - E_aware) / E_ignored in percent; NaN when not comparable.
double energy_saving_percent(const Comparison& comparison);

/// Each OMPL run's budget for comparing with `planned`: `budget_s` when
/// given, else the wall time `planned` took; never past the mission's deadline.
double baseline_budget(const mission::Mission& mission, const PlanResult& planned, std::optional<double> budget_s);

/// Whether RRT* found a path in its budget: a first solution, and a path.
bool baseline_found(const Comparison& comparison);
bool sampler_found(const PlanResult& result);

/// `result` as a planner that found no path: no path and no speeds,
/// J_total infinite (so that any plan costs less), every other figure NaN
/// (null in JSON) and every check false. A sampling planner that found none
/// reports the straight start-to-goal line, scored as infeasible (for `plan
/// --algorithm rrtstar`); a comparison shows no path where none was found.
void forget_unfound_path(PlanResult& result);

/// Runs RRT*, informed RRT* and BIT* on `mission` for `budget_s` each with
/// `planned`'s seed and energy weighting, so that they differ from it only in
/// the planner; and where the plan kept a planning margin, each once more
/// with the trees wider by it (Baseline::with_margin). A side that finds no
/// path has none (forget_unfound_path). The runs share `workers` threads (0:
/// one per core), so that each has a core for its whole budget and the six
/// take three budgets' time on two cores, not six.
Comparison compare_with_baselines(const mission::Mission& mission, const PlanResult& planned, double budget_s,
                                  const optim::Termination& termination = {}, unsigned workers = 0);

/// "RRT*", "informed RRT*", "BIT*": an algorithm id as people write it.
std::string baseline_display_name(const std::string& algorithm);

/// When a baseline's lower J_total comes with less clearance than the plan
/// keeps: the sentence that says so, naming each such baseline and what it
/// reaches with the plan's margin (the terminal and comparison.json both
/// print it); nullopt otherwise. A lower J alone reads as a better path where
/// it may only pass closer to the trees (issue 31).
std::optional<std::string> clearance_note(const mission::Mission& mission, const Comparison& comparison);

/// "RRT* and BIT* found no path in their 0.015 s budget (seed 1)": the OMPL
/// sides with no path (those with the margin "... with the margin");
/// nullopt when each found one. The terminal says it on stderr.
std::optional<std::string> unfound_note(const Comparison& comparison);

/// comparison.json: every side's J_total, length_m, energy_J, feasible,
/// collision_free, min clearance, planning time and (OMPL) time to first
/// solution, and per side whether it found a path (`found`); "baseline" and
/// "baseline_with_margin" are RRT*'s, "baselines" has each OMPL planner in
/// the world and with the margin; which of the plan and RRT* has the lower
/// J_total, and by how much (with clearance_note); the energy-ignored plan
/// and the energy saving when there is one.
nlohmann::json comparison_to_json(const mission::Mission& mission, const Comparison& comparison);

}  // namespace uavplan::planning
