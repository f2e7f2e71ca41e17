// What a comparison says: the clearance note and comparison.json.
#include <cmath>
#include <cstdio>

#include "uavplan/io/number_text.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/planning/comparison.hpp"

namespace uavplan::planning {

namespace {

nlohmann::json side(const PlanResult& r) {
  nlohmann::json j = io::breakdown_to_json(r.cost);
  j["algorithm"] = r.algorithm;
  j["found"] = r.path.size() >= 2;  // false: the OMPL planner found no path in its budget
  j["planning_time_s"] = r.wall_time_s;
  j["time_to_first_solution_s"] =
      r.time_to_first_solution_s >= 0 ? nlohmann::json(r.time_to_first_solution_s) : nlohmann::json();
  nlohmann::json path = nlohmann::json::array();
  for (const Vec3& p : r.path) path.push_back({p.x(), p.y(), p.z()});
  j["waypoints_enu"] = path;
  return j;
}

nlohmann::json ratio(double baseline, double planned) {
  return std::isfinite(baseline) && std::isfinite(planned) && planned > 0 ? nlohmann::json(baseline / planned)
                                                                          : nlohmann::json();
}

std::string metres(double v) { return io::number_text(std::round(v * 100) / 100) + " m"; }

// "a", "a and b", "a, b and c".
std::string listed(const std::vector<std::string>& items) {
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i)
    text += (i == 0 ? "" : (i + 1 == items.size() ? " and " : ", ")) + items[i];
  return text;
}

}  // namespace

std::optional<std::string> clearance_note(const mission::Mission&, const Comparison& c) {
  const auto& plan = c.planned.cost;
  // The baselines whose lower J_total comes with less room than the plan keeps.
  std::vector<const Baseline*> closer;
  for (const Baseline& b : c.baselines)
    if (sampler_found(b.world) && b.world.cost.J_total < plan.J_total && std::isfinite(b.world.cost.min_clearance_m) &&
        b.world.cost.min_clearance_m < plan.min_clearance_m - 0.01)
      closer.push_back(&b);
  if (closer.empty()) return std::nullopt;
  std::vector<std::string> names, passes, with_margin;
  for (const Baseline* b : closer) {
    names.push_back(b->world.algorithm + "'s");
    passes.push_back(metres(b->world.cost.min_clearance_m));
    if (b->with_margin)
      with_margin.push_back(
          b->world.algorithm +
          (sampler_found(*b->with_margin)
               ? " reaches J_total " + io::number_text(std::round(b->with_margin->cost.J_total * 1000) / 1000)
               : " finds no path"));
  }
  const bool one = closer.size() == 1;
  std::string note = listed(names) + " lower J_total " + (one ? "comes" : "come") +
                     " with less room: " + (one ? "it passes " : "they pass ") + listed(passes) +
                     " beyond r + r_safe, the plan " + metres(plan.min_clearance_m);
  if (c.margin_m > 0)
    note += " (the plan keeps a " + metres(c.margin_m) + " planning margin, " +
            (one ? closer.front()->world.algorithm : std::string("they")) + " none)";
  if (!with_margin.empty()) note += "; with the same margin " + listed(with_margin);
  return note;
}

std::optional<std::string> unfound_note(const Comparison& c) {
  std::vector<std::string> none;
  for (const Baseline& b : c.baselines)
    if (!sampler_found(b.world)) none.push_back(baseline_display_name(b.world.algorithm));
  for (const Baseline& b : c.baselines)
    if (b.with_margin && !sampler_found(*b.with_margin))
      none.push_back(baseline_display_name(b.world.algorithm) + " with the margin");
  if (none.empty()) return std::nullopt;
  char budget[64];
  std::snprintf(budget, sizeof budget, " s budget (seed %llu)", static_cast<unsigned long long>(c.planned.seed));
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.3f", c.budget_s);
  return listed(none) + " found no path in " + (none.size() == 1 ? "its " : "their ") + seconds + budget;
}

nlohmann::json comparison_to_json(const mission::Mission& mission, const Comparison& c) {
  const PlanResult& rrt = c.rrtstar();
  const double a = c.planned.cost.J_total, b = rrt.cost.J_total;
  nlohmann::json j;
  j["mission"] = mission.name;
  j["seed"] = c.planned.seed;
  j["energy_ignored"] = c.planned.energy_ignored;
  j["budget_s"] = c.budget_s;
  j["planned"] = side(c.planned);
  j["baseline"] = side(rrt);
  // Lower J_total wins; a tie (or two infinite costs) is nobody's.
  j["lower_cost"] =
      a < b ? nlohmann::json(c.planned.algorithm) : (b < a ? nlohmann::json(rrt.algorithm) : nlohmann::json());
  j["J_total_ratio_baseline_to_planned"] = ratio(b, a);
  j["margin_m"] = c.margin_m;
  const auto& rrt_wide = c.baselines.front().with_margin;
  j["baseline_with_margin"] = rrt_wide ? side(*rrt_wide) : nlohmann::json();
  // Issue 29: every OMPL planner, in the world and with the plan's margin.
  nlohmann::json all = nlohmann::json::array();
  for (const Baseline& base : c.baselines)
    all.push_back({{"algorithm", base.world.algorithm},
                   {"world", side(base.world)},
                   {"J_total_ratio_to_planned", ratio(base.world.cost.J_total, a)},
                   {"with_margin", base.with_margin ? side(*base.with_margin) : nlohmann::json()},
                   {"with_margin_J_total_ratio_to_planned",
                    base.with_margin ? ratio(base.with_margin->cost.J_total, a) : nlohmann::json()}});
  j["baselines"] = all;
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
