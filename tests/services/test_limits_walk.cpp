// The parameter table (mission/parameters.hpp) walked through the mission
// loader and the DDS admission checks (services/common/validation.cpp, then
// the estimator's validate_mission): at each end of every range, and just
// past it, both must say the same. A mission that plans in this process is
// accepted over DDS, and a number the loader refuses is refused there too
// (the loader once took 10000 migrants, the wire at most 256).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "convert.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/mission/parameters.hpp"
#include "validation.hpp"

using namespace uavplan;

namespace {

// Small enough that the largest islands x particles fit the swarm budget;
// one migrant, so that two particles are enough; the tree under the start
// and goal heights, so that the largest safety radius keeps them clear.
const char* kBase = R"(
name: walk
frame: enu
area: {size_m: [40, 30], height_m: 20}
terrain: {flat_m: 0}
start: {x: 2, y: 2, agl_m: 2}
goal: {x: 38, y: 28, agl_m: 2}
obstacles:
  - {id: a, x: 20, y: 15, radius_m: 1, height_m: 1}
planner: {particles: 300, migration: {migrants: 1}}
)";

// The base mission for `p`: with the energy model `p` belongs to, and a
// given efficiency (so that a momentum value at the end of its range is not
// refused for the eta it derives) unless `p` is hover_power_w.
YAML::Node base_for(const mission::Parameter& p) {
  YAML::Node root = YAML::Load(kBase);
  if (p.model == mission::Model::paper)
    root["vehicle"]["energy"]["model"] = "paper";
  else if (p.key != "vehicle.energy.hover_power_w")
    root["vehicle"]["energy"]["efficiency"] = 0.7;
  return root;
}

void put(YAML::Node node, const std::vector<std::string>& parts, std::size_t i, const std::string& value) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = YAML::Load(value);
    return;
  }
  put(node[parts[i]], parts, i + 1, value);
}

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// The loader's verdict on the base mission with `p` set to `v` (YAML text),
// or on the base mission alone.
bool loads(const mission::Parameter& p, std::optional<double> v, mission::Mission& loaded, std::string& why) {
  YAML::Node root = base_for(p);
  std::vector<std::string> parts;
  std::stringstream key{std::string(p.key)};
  for (std::string part; std::getline(key, part, '.');) parts.push_back(part);
  if (v) put(root, parts, 0, number(*v));
  std::ostringstream text;
  text << root;
  try {
    loaded = mission::load_mission_text(text.str(), "walk.yaml");
    return true;
  } catch (const mission::MissionError& e) {
    why = e.what();
    return false;
  }
}

// What the estimator admits: the request and world checks, then the
// mission rules on the mission rebuilt from the samples.
bool admitted(const mission::Mission& in, std::string& why) {
  mission::Mission m = in;
  if (m.planner.waypoints == 0) m.planner.waypoints = 10;  // `auto` is resolved by the client
  const auto request = dds::request_from_mission(m, "walk-1", "walk", false);
  const auto world = dds::world_to_msg(m);
  for (const auto& rejection :
       {dds::check_request(request), dds::check_world(world), dds::check_endpoints(request, world)})
    if (rejection) {
      why = rejection->message;
      return false;
    }
  try {
    mission::validate_mission(dds::mission_from_request(request, world, m.planner.islands), "request");
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
  return true;
}

// The values at each end of the range that the field's type can hold, and
// just past it.
struct Probe {
  double value;
  bool in_range;
};
std::vector<Probe> probes(const mission::Parameter& p) {
  const auto& r = p.range;
  const double step_lo = p.integer ? 1 : std::max(1e-9, std::abs(r.lo) * 1e-9);
  const double step_hi = p.integer ? 1 : std::max(1e-9, std::abs(r.hi) * 1e-9);
  std::vector<Probe> out{
      {r.lo_open ? std::nextafter(r.lo, r.hi) : r.lo, true},
      {r.hi_open ? std::nextafter(r.hi, r.lo) : r.hi, true},
      {r.hi_open ? r.hi : r.hi + step_hi, false},
  };
  // Below an unsigned field's 0 nothing can be sent; the word's value is no number.
  const double below = r.lo_open ? r.lo : r.lo - step_lo;
  if (!(p.key == "planner.seed") && !(p.word.size() && below == p.word_value)) out.push_back({below, false});
  return out;
}

// In range but refused at the low end for a rule that spans keys: the
// area's top under the start; an eta derived from no hover power.
const std::set<std::string> kRefusedAtTheLowEnd = {"area.height_m", "vehicle.energy.hover_power_w"};

}  // namespace

TEST(LimitsWalk, EveryRangeMeansTheSameInTheLoaderAndOverDds) {
  int walked = 0;
  for (const auto& p : mission::kParameters) {
    if (!p.field.valid()) continue;  // no field: its reader checks it, nothing of it crosses DDS alone
    for (const auto& [v, in_range] : probes(p)) {
      SCOPED_TRACE(std::string(p.key) + " = " + number(v));
      mission::Mission loaded;
      std::string why;
      const bool loaded_ok = loads(p, v, loaded, why);
      if (in_range) {
        if (!loaded_ok) {
          EXPECT_TRUE(kRefusedAtTheLowEnd.count(std::string(p.key)) && v == probes(p)[0].value) << why;
          continue;
        }
        EXPECT_TRUE(admitted(loaded, why)) << "plans in this process, refused over DDS: " << why;
        ++walked;
      } else {
        EXPECT_FALSE(loaded_ok) << "the loader takes a value outside " << mission::range_text(p);
        // The same value in a request built from a valid mission.
        mission::Mission m;
        ASSERT_TRUE(loads(p, std::nullopt, m, why)) << why;
        p.field.set(m, v);
        EXPECT_FALSE(admitted(m, why)) << "refused by the loader, admitted over DDS";
      }
    }
  }
  EXPECT_GE(walked, 80);
}

// An ENU field may lie west and south of its origin (polygon_m within
// 100 km of it): its box's x_max and y_max are negative, and the world
// sample must pass as the mission did (it was refused for a "width" <= 0).
TEST(LimitsWalk, AFieldSouthWestOfItsOriginIsAdmittedOverDds) {
  const auto m = mission::load_mission_text(R"(
frame: enu
area: {polygon_m: [[-40, -30], [-2, -30], [-2, -2], [-40, -2]], height_m: 20}
start: {x: -38, y: -28, agl_m: 2}
goal: {x: -4, y: -4, agl_m: 2}
)",
                                            "south-west.yaml");
  ASSERT_LT(m.world.area.x_max_m, 0);
  std::string why;
  EXPECT_TRUE(admitted(m, why)) << why;
}
