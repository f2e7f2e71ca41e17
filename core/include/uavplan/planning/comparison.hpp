#pragma once
// A plan against the RRT* baseline at equal wall time: what the comparator
// service and `uavplan plan --compare` report.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "uavplan/planning/planner.hpp"

namespace uavplan::planning {

struct Comparison {
  PlanResult planned;   ///< the swarm's (or the pool's) result
  PlanResult baseline;  ///< RRT*'s, scored by the same cost model
  double budget_s = 0;  ///< RRT*'s wall-clock budget
  /// The same planner, settings and seed as `planned` with p_energy = 0,
  /// when `planned` is energy-aware: the paper's energy comparison.
  std::optional<PlanResult> energy_ignored;
  /// The planning margin `planned` kept (planning_margin.hpp); 0: none.
  double margin_m = 0;
  /// RRT* again, at the same budget, in the world the plan searched (the
  /// trees wider by margin_m) and scored in the real one: like for like in
  /// clearance (issue 29). Only where margin_m > 0.
  std::optional<PlanResult> baseline_with_margin;
};

/// Plans `mission` as `planned` was, but with p_energy = 0, and scores the
/// path with the full cost model, so that its J_total compares with the
/// others.
PlanResult plan_energy_ignored_twin(const mission::Mission& mission, const optim::Termination& termination = {});

/// Scores `result`'s path with the full (energy-aware) cost model.
void score_energy_aware(const mission::Mission& mission, PlanResult& result);

/// (E_ignored - E_aware) / E_ignored in percent; NaN when not comparable.
double energy_saving_percent(const Comparison& comparison);

/// RRT*'s budget for comparing with `planned`: `budget_s` when given, else
/// the wall time `planned` took; never past the mission's deadline.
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

/// Runs RRT* on `mission` for `budget_s` with `planned`'s seed and energy
/// weighting, so that the two differ only in the planner; and where the
/// plan kept a planning margin, once more with the trees wider by it
/// (baseline_with_margin). When RRT* finds no path a side has none
/// (forget_unfound_path).
Comparison compare_with_rrtstar(const mission::Mission& mission, const PlanResult& planned, double budget_s,
                                const optim::Termination& termination = {});

/// When the baseline's lower J_total comes with less clearance than the
/// plan keeps: the sentence that says so (the terminal and comparison.json
/// both print it); nullopt otherwise. A lower J alone reads as a better
/// path where it may only pass closer to the trees (issue 31).
std::optional<std::string> clearance_note(const mission::Mission& mission, const Comparison& comparison);

/// comparison.json: both planners' J_total, length_m, energy_J, feasible,
/// collision_free, min clearance, planning time and (RRT*) time to first
/// solution, and per side whether it found a path (`found`); which has the
/// lower J_total, and by how much (with clearance_note); the energy-ignored
/// plan and the energy saving when there is one.
nlohmann::json comparison_to_json(const mission::Mission& mission, const Comparison& comparison);

}  // namespace uavplan::planning
