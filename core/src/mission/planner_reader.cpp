// weights (the cost function's) and planner: how to search.
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"
#include "yaml_reader.hpp"

namespace uavplan::mission::reading {

void read_weights(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node w = root["weights"];
  if (!w) return;
  r.expect_map(w, "weights", Reader::keys("weights", {}));
  r.read_numbers(w, "weights", m);
}

void read_planner(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node pl = root["planner"];
  if (!pl) return;
  r.expect_map(pl, "planner", Reader::keys("planner", {"preset", "algorithm", "migration", "params"}));
  r.read_numbers(pl, "planner", m);
  auto& s = m.planner;
  r.optional(pl, "planner", "preset", [&](const YAML::Node& n, const std::string& p) {
    s.preset = r.text(n, p);
    if (!planning::find_preset(s.preset))
      r.fail(n, p, "expected one of " + planning::preset_names() + ", got '" + Reader::shown(s.preset) + "'");
  });
  r.optional(pl, "planner", "algorithm", [&](const YAML::Node& n, const std::string& p) {
    s.algorithm = r.text(n, p);
    s.algorithm_given = true;
    auto names = optim::algorithm_names();
    names.insert(names.end(), {planning::kRrtStar, planning::kInformedRrtStar, planning::kBitStar});
    if (std::find(names.begin(), names.end(), s.algorithm) == names.end()) {
      std::string list;
      for (const auto& a : names) list += (list.empty() ? "" : ", ") + a;
      r.fail(n, p, "expected one of " + list + ", got '" + s.algorithm + "'");
    }
  });
  r.optional(pl, "planner", "migration", [&](const YAML::Node& mg, const std::string& p) {
    r.expect_map(mg, p, Reader::keys(p, {}));
    r.read_numbers(mg, p, m);
  });
  r.optional(pl, "planner", "params", [&](const YAML::Node& params, const std::string& p) {
    if (params.IsNull()) return;
    if (!params.IsMap()) r.fail(params, p, "expected a mapping of option names to numbers");
    for (const auto& kv : params) {
      const auto key = kv.first.Scalar();
      s.params[key] = r.number(kv.second, p + "." + key);
    }
  });
  // Migrants against particles and the swarm budget: check_mission's.
}

}  // namespace uavplan::mission::reading
