#include "uavplan/planning/comparison.hpp"

#include <algorithm>
#include <cmath>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/planning/planning_margin.hpp"

namespace uavplan::planning {

double baseline_budget(const mission::Mission& mission, const PlanResult& planned, std::optional<double> budget_s) {
  const double budget = budget_s.value_or(planned.wall_time_s);
  // OMPL needs a positive budget; a plan that took no measurable time still
  // gives RRT* a millisecond.
  return std::clamp(budget, 1e-3, std::max(1e-3, mission.planner.deadline_s));
}

Comparison compare_with_rrtstar(const mission::Mission& mission, const PlanResult& planned, double budget_s,
                                const optim::Termination& termination) {
  mission::Mission m = mission;
  m.planner.algorithm = kRrtStar;
  m.planner.seed = planned.seed;
  m.planner.params = {{"budget_s", budget_s}};
  Comparison c;
  c.planned = planned;
  c.baseline = plan_mission(m, {planned.energy_ignored}, termination);
  c.budget_s = budget_s;
  if (!baseline_found(c)) forget_unfound_path(c.baseline);
  // The margin the plan kept (the same choice planning made: deterministic), unless it planned again without.
  c.margin_m = planned.margin_dropped ? 0.0 : searched_mission(mission, false).margin_m;
  if (c.margin_m > 0 && !termination.canceled()) {
    PlanResult wide = plan_mission(widened_mission(m, c.margin_m), {planned.energy_ignored}, termination);
    if (sampler_found(wide))
      wide.cost = cost::CostModel(mission, planned.energy_ignored ? 0.0 : mission.weights.energy)
                      .breakdown(wide.path, wide.speeds);
    else
      forget_unfound_path(wide);
    c.baseline_with_margin = std::move(wide);
  }
  return c;
}

bool sampler_found(const PlanResult& r) { return r.time_to_first_solution_s >= 0 && r.path.size() >= 2; }

bool baseline_found(const Comparison& c) { return sampler_found(c.baseline); }

void forget_unfound_path(PlanResult& result) {
  cost::CostBreakdown none;  // every check false
  none.length_m = none.J_range = none.J_safe = none.J_task = none.J_area = NAN;
  none.energy_J = none.J_energy = none.min_clearance_m = none.flight_time_s = NAN;
  none.battery_percent = none.max_airspeed_mps = NAN;
  none.J_total = INFINITY;
  none.energy_model = result.cost.energy_model;
  result.cost = none;
  result.path.clear();
  result.speeds.clear();
  result.time_to_first_solution_s = -1;
}

PlanResult plan_energy_ignored_twin(const mission::Mission& mission, const optim::Termination& termination) {
  PlanResult r = plan_mission(mission, {true}, termination);
  score_energy_aware(mission, r);
  return r;
}

void score_energy_aware(const mission::Mission& mission, PlanResult& result) {
  result.cost = cost::CostModel(mission).breakdown(result.path, result.speeds);
}

double energy_saving_percent(const Comparison& c) {
  if (!c.energy_ignored) return NAN;
  const double aware = c.planned.cost.energy_J, ignored = c.energy_ignored->cost.energy_J;
  return std::isfinite(aware) && std::isfinite(ignored) && ignored > 0 ? 100 * (ignored - aware) / ignored : NAN;
}

namespace {

nlohmann::json side(const PlanResult& r) {
  nlohmann::json j = io::breakdown_to_json(r.cost);
  j["algorithm"] = r.algorithm;
  j["found"] = r.path.size() >= 2;  // false: RRT* found no path in its budget
  j["planning_time_s"] = r.wall_time_s;
  j["time_to_first_solution_s"] =
      r.time_to_first_solution_s >= 0 ? nlohmann::json(r.time_to_first_solution_s) : nlohmann::json();
  nlohmann::json path = nlohmann::json::array();
  for (const Vec3& p : r.path) path.push_back({p.x(), p.y(), p.z()});
  j["waypoints_enu"] = path;
  return j;
}

}  // namespace

std::optional<std::string> clearance_note(const mission::Mission&, const Comparison& c) {
  const auto& plan = c.planned.cost;
  const auto& base = c.baseline.cost;
  if (!baseline_found(c) || !(base.J_total < plan.J_total) || !std::isfinite(base.min_clearance_m) ||
      !(base.min_clearance_m < plan.min_clearance_m - 0.01))
    return std::nullopt;
  const auto metres = [](double v) { return io::number_text(std::round(v * 100) / 100) + " m"; };
  const double margin = c.margin_m;
  std::string note = c.baseline.algorithm + "'s lower J_total comes with less room: it passes " +
                     metres(base.min_clearance_m) + " beyond r + r_safe, the plan " + metres(plan.min_clearance_m);
  if (margin > 0)
    note += " (the plan keeps a " + metres(margin) + " planning margin, " + c.baseline.algorithm + " none)";
  if (c.baseline_with_margin && sampler_found(*c.baseline_with_margin))
    note += "; with the same margin " + c.baseline.algorithm + " reaches J_total " +
            io::number_text(std::round(c.baseline_with_margin->cost.J_total * 1000) / 1000);
  return note;
}

nlohmann::json comparison_to_json(const mission::Mission& mission, const Comparison& c) {
  const double a = c.planned.cost.J_total, b = c.baseline.cost.J_total;
  nlohmann::json j;
  j["mission"] = mission.name;
  j["seed"] = c.planned.seed;
  j["energy_ignored"] = c.planned.energy_ignored;
  j["budget_s"] = c.budget_s;
  j["planned"] = side(c.planned);
  j["baseline"] = side(c.baseline);
  // Lower J_total wins; a tie (or two infinite costs) is nobody's.
  j["lower_cost"] =
      a < b ? nlohmann::json(c.planned.algorithm) : (b < a ? nlohmann::json(c.baseline.algorithm) : nlohmann::json());
  j["J_total_ratio_baseline_to_planned"] =
      std::isfinite(a) && std::isfinite(b) && a > 0 ? nlohmann::json(b / a) : nlohmann::json();
  j["margin_m"] = c.margin_m;
  j["baseline_with_margin"] = c.baseline_with_margin ? side(*c.baseline_with_margin) : nlohmann::json();
  const auto note = clearance_note(mission, c);
  j["clearance_note"] = note ? nlohmann::json(*note) : nlohmann::json();
  if (c.energy_ignored) {
    j["energy_ignored"] = side(*c.energy_ignored);
    const double saving = energy_saving_percent(c);
    j["energy_saving_percent"] = std::isfinite(saving) ? nlohmann::json(saving) : nlohmann::json();
  }
  return j;
}

}  // namespace uavplan::planning
