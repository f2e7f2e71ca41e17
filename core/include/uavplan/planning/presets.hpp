#pragma once
// Presets (optimizers.md "Presets and extensions"): a named, documented
// algorithm with its options. `paper` is the paper's GEPSO exactly (Table 1,
// box-uniform initialisation), for reproduction; `default` is the best
// configuration measured (docs/results.md), used when the user names none.
#include <map>
#include <string>
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::planning {

struct Preset {
  std::string name;
  std::string algorithm;
  std::map<std::string, double> params;
  std::string description;
};

inline constexpr const char* kDefaultPreset = "default";

const std::vector<Preset>& presets();
/// nullptr when there is no such preset.
const Preset* find_preset(const std::string& name);
/// "default, paper": for messages.
std::string preset_names();
/// A name the pool's default planner may take: a preset or a registered algorithm.
bool is_planner_name(const std::string& name);

/// The planner settings with the preset applied: its algorithm unless the
/// user chose one (`algorithm_chosen`), its options under the user's own
/// (the user's win). A chosen algorithm other than the preset's keeps only
/// the preset's seeding options (the others belong to the preset's
/// algorithm). Records the preset's name. Throws std::invalid_argument for
/// an unknown preset.
mission::PlannerSettings with_preset(mission::PlannerSettings planner, const std::string& preset,
                                     bool algorithm_chosen);

}  // namespace uavplan::planning
