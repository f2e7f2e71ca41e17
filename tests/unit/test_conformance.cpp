// cost-model.md conformance: every vector of vectors/expected.json, every
// result field, to 1e-9 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/mission/mission_loader.hpp"

using namespace uavplan;

namespace {

const std::string kVectors = std::string(UAVPLAN_TEST_DATA) + "/vectors/";

nlohmann::json expected() {
  std::ifstream in(kVectors + "expected.json");
  return nlohmann::json::parse(in);
}

void expect_close(double got, const nlohmann::json& want, const std::string& what) {
  if (want.is_null()) {
    EXPECT_TRUE(std::isinf(got) && got > 0) << what << ": expected +inf, got " << got;
    return;
  }
  const double w = want.get<double>();
  const double tolerance = 1e-9 * std::max(std::abs(w), 1e-12);
  EXPECT_NEAR(got, w, tolerance) << what;
}

}  // namespace

TEST(Conformance, EveryVectorMatchesEveryField) {
  const auto all = expected();
  int checked = 0;
  for (const auto& [file, cases] : all["cases"].items()) {
    const auto mission = mission::load_mission_file(kVectors + file);
    const cost::CostModel cost(mission);
    for (const auto& c : cases) {
      Path path;
      for (const auto& p : c["path"]) path.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      const auto b = cost.breakdown(path);
      const auto& e = c["expected"];
      const std::string why = file + ": " + c["why"].get<std::string>();
      expect_close(b.length_m, e["length_m"], why + " length_m");
      expect_close(b.J_range, e["J_range"], why + " J_range");
      expect_close(b.J_safe, e["J_safe"], why + " J_safe");
      expect_close(b.J_task, e["J_task"], why + " J_task");
      expect_close(b.J_area, e["J_area"], why + " J_area");
      expect_close(b.energy_J, e["energy_J"], why + " energy_J");
      expect_close(b.J_energy, e["J_energy"], why + " J_energy");
      expect_close(b.J_total, e["J_total"], why + " J_total");
      EXPECT_EQ(b.feasible, e["feasible"].get<bool>()) << why;
      for (const char* check : {"above_terrain", "within_band", "inside_area"})
        if (e.contains(check)) {
          const bool got = check[0] == 'a' ? b.above_terrain : check[0] == 'w' ? b.within_band : b.inside_area;
          EXPECT_EQ(got, e[check].get<bool>()) << why << " " << check;
        }
      EXPECT_EQ(b.flyable, b.feasible && b.above_terrain && b.within_band && b.inside_area) << why;
      // The optimiser's objective is the same number as the breakdown's.
      expect_close(cost.total(path), e["J_total"], why + " total()");
      ++checked;
    }
  }
  EXPECT_GE(checked, 31);
}

TEST(Conformance, GeodeticMissionConvertsToTheExpectedEnu) {
  const auto g = expected()["geodetic_enu"];
  const auto m = mission::load_mission_file(kVectors + "small-geodetic.yaml");
  constexpr double mm = 1e-3;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.start[i], g["start"][i].get<double>(), mm);
    EXPECT_NEAR(m.goal[i], g["goal"][i].get<double>(), mm);
  }
  EXPECT_NEAR(m.world.area.width_m, g["area_size_m"][0].get<double>(), mm);
  EXPECT_NEAR(m.world.area.depth_m, g["area_size_m"][1].get<double>(), mm);
  ASSERT_EQ(m.world.obstacles.size(), g["obstacles"].size());
  for (std::size_t k = 0; k < m.world.obstacles.size(); ++k) {
    EXPECT_NEAR(m.world.obstacles[k].center.x(), g["obstacles"][k][0].get<double>(), mm);
    EXPECT_NEAR(m.world.obstacles[k].center.y(), g["obstacles"][k][1].get<double>(), mm);
  }
}
