// vehicle: safety radius, speeds and limits, the energy model's keys; and
// the wind, which acts through the momentum model.
#include "uavplan/cost/momentum_power.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/mission/limits.hpp"
#include "yaml_reader.hpp"

namespace uavplan::mission::reading {

namespace {

// The first key of `model`'s own (the table's) that the mapping holds.
std::optional<std::string> key_of(const YAML::Node& map, Model model) {
  for (const Parameter& p : kParameters)
    if (p.model == model && p.parent() == "vehicle.energy" && map[std::string(p.name())]) return std::string(p.name());
  return std::nullopt;
}

EnergyModelKind read_energy_model(const Reader& r, const YAML::Node& e, const std::string& p) {
  EnergyModelKind model = EnergyModelKind::momentum;
  r.optional(e, p, "model", [&](const YAML::Node& n, const std::string& q) {
    const std::string name = r.text(n, q);
    if (name != "momentum" && name != "paper")
      r.fail(n, q, "expected momentum (cost-model.md 4c) or paper (section 4), got '" + Reader::shown(name) + "'");
    model = name == "paper" ? EnergyModelKind::paper : EnergyModelKind::momentum;
  });
  // A key of the other model than the one named is an error (mission-file.md).
  if (const auto key = key_of(e, Model::paper); key && model == EnergyModelKind::momentum) {
    if (e["model"]) r.fail(e[*key], p + "." + *key, "is a key of the paper energy model, not of model: momentum");
    r.fail(e[*key], p + "." + *key,
           "is a key of the paper energy model, but the default model is now momentum (cost-model.md 4c): add "
           "`model: paper` to vehicle.energy to keep the paper's model, or remove the paper's keys");
  }
  if (const auto key = key_of(e, Model::momentum); key && model == EnergyModelKind::paper)
    r.fail(e[*key], p + "." + *key, "is a key of the momentum energy model, not of model: paper");
  if (e["hover_power_w"] && e["efficiency"])
    r.fail(e, p, "expected one of hover_power_w or efficiency, not both (either sets eta)");
  return model;
}

void read_energy(const Reader& r, const YAML::Node& e, const std::string& p, Mission& m) {
  r.expect_map(e, p, Reader::keys(p, {"model"}));
  auto& en = m.vehicle.energy;
  en.model = read_energy_model(r, e, p);
  r.read_numbers(e, p, m);
  // The eta it derives is check_mission's to judge (the rule spans keys).
}

}  // namespace

void read_vehicle(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node v = root["vehicle"];
  if (!v) return;
  r.expect_map(v, "vehicle", Reader::keys("vehicle", {"speed_range_mps", "energy"}));
  r.read_numbers(v, "vehicle", m);
  auto& veh = m.vehicle;
  r.optional(v, "vehicle", "energy", [&](const YAML::Node& e, const std::string& p) { read_energy(r, e, p, m); });
  // Its range (and the energy model it needs) are check_mission's.
  r.optional(v, "vehicle", "speed_range_mps", [&](const YAML::Node& n, const std::string& p) {
    const auto range = r.numbers(n, p, 2);
    veh.speed_range = SpeedRange{range[0], range[1]};
  });
}

// wind: {speed_mps, from_deg} (cost-model.md 4d), momentum model only.
void read_wind(const Reader& r, const YAML::Node& root, Mission& m) {
  const YAML::Node w = root["wind"];
  if (!w) return;
  if (m.vehicle.energy.model == EnergyModelKind::paper)
    r.fail(w, "wind", "wind acts only through the momentum energy model; remove it, or use model: momentum");
  r.expect_map(w, "wind", Reader::keys("wind", {}));
  r.read_numbers(w, "wind", m);
}

}  // namespace uavplan::mission::reading
