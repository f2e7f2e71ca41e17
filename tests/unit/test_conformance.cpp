// cost-model.md conformance: every vector of vectors/expected.json, every
// result field, to 1e-9 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/cost/momentum_power.hpp"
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
      const std::vector<double> speeds =
          c.contains("speeds") ? c["speeds"].get<std::vector<double>>() : std::vector<double>{};
      const auto b = cost.breakdown(path, speeds);
      const auto& e = c["expected"];
      const std::string why = file + ": " + c["why"].get<std::string>();
      for (const auto& [field, got] : {std::pair{"length_m", b.length_m},
                                       {"J_range", b.J_range},
                                       {"J_safe", b.J_safe},
                                       {"J_task", b.J_task},
                                       {"J_area", b.J_area},
                                       {"energy_J", b.energy_J},
                                       {"J_energy", b.J_energy},
                                       {"J_total", b.J_total},
                                       {"flight_time_s", b.flight_time_s},
                                       {"battery_percent", b.battery_percent}})
        expect_close(got, e[field], why + " " + field);
      EXPECT_EQ(b.feasible, e["feasible"].get<bool>()) << why;
      for (const auto& [check, got] : {std::pair{"above_terrain", b.above_terrain},
                                       {"within_band", b.within_band},
                                       {"inside_area", b.inside_area},
                                       {"within_limits", b.within_limits},
                                       {"within_battery", b.within_battery}})
        if (e.contains(check)) {
          EXPECT_EQ(got, e[check].get<bool>()) << why << " " << check;
        }
      EXPECT_EQ(mission::to_string(b.energy_model), e["energy_model"].get<std::string>()) << why;
      const auto want_speeds = e["speeds_mps"].get<std::vector<double>>();
      ASSERT_EQ(b.speeds_mps.size(), want_speeds.size()) << why;
      for (std::size_t j = 0; j < want_speeds.size(); ++j)
        expect_close(b.speeds_mps[j], want_speeds[j], why + " speeds_mps[" + std::to_string(j) + "]");
      EXPECT_EQ(b.flyable,
                b.feasible && b.above_terrain && b.within_band && b.inside_area && b.within_limits && b.within_battery)
          << why;
      // total() is the same number as the breakdown's.
      expect_close(cost.total(path, speeds), e["J_total"], why + " total()");
      ++checked;
    }
  }
  EXPECT_EQ(checked, 77);
}

TEST(Conformance, GeodeticMissionConvertsToTheExpectedEnu) {
  const auto g = expected()["geodetic_enu"];
  const auto m = mission::load_mission_file(kVectors + "small-geodetic.yaml");
  constexpr double mm = 1e-3;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.start[i], g["start"][i].get<double>(), mm);
    EXPECT_NEAR(m.goal[i], g["goal"][i].get<double>(), mm);
  }
  EXPECT_NEAR(m.world.area.x_max_m, g["area_size_m"][0].get<double>(), mm);
  EXPECT_NEAR(m.world.area.y_max_m, g["area_size_m"][1].get<double>(), mm);
  ASSERT_EQ(m.world.obstacles.size(), g["obstacles"].size());
  for (std::size_t k = 0; k < m.world.obstacles.size(); ++k) {
    EXPECT_NEAR(m.world.obstacles[k].center.x(), g["obstacles"][k][0].get<double>(), mm);
    EXPECT_NEAR(m.world.obstacles[k].center.y(), g["obstacles"][k][1].get<double>(), mm);
  }
}

// vectors/iris-power.json: the momentum model (cost-model.md 4c) with the
// IRIS vehicle against its expected figures (1e-9) and against the measured
// flight power (within 6 % level, 5 % climb and descent).
TEST(Conformance, MomentumModelMatchesTheMeasuredIrisPower) {
  std::ifstream in(kVectors + "iris-power.json");
  const auto iris = nlohmann::json::parse(in);
  const auto& v = iris["vehicle"];
  mission::MomentumParams p;
  p.mass_kg = v["mass_kg"];
  p.rotors = v["rotors"];
  p.rotor_radius_m = v["rotor_radius_m"];
  p.drag_area_m2 = v["drag_area_m2"];
  p.profile_power_w = v["profile_power_w"];
  p.tip_speed_mps = v["tip_speed_mps"];
  p.induced_factor = v["induced_factor"];
  p.efficiency = v["efficiency"].get<double>();
  p.avionics_w = v["avionics_w"];
  p.air_density = v["air_density"];
  const cost::MomentumPower power(p, Vec3::Zero());
  const auto& tol = iris["tolerance"];
  const auto check = [&](const nlohmann::json& point, const Vec3& velocity, double measured_tolerance,
                         const std::string& what) {
    const double got = power.power_w(velocity, Vec3::Zero());
    expect_close(got, point["model_w"], what + " model_w");
    const double measured = point["measured_w"];
    EXPECT_LE(std::abs(got / measured - 1), measured_tolerance) << what << ": " << got << " W against " << measured;
  };
  int level = 0;
  for (const auto& point : iris["level"]) {
    check(point, {point["speed_mps"].get<double>(), 0, 0}, tol["measured_level_rel"], "level " + std::to_string(level));
    ++level;
  }
  EXPECT_EQ(level, 15);
  check(iris["climb"], {0, 0, iris["climb"]["speed_mps"].get<double>()}, tol["measured_climb_rel"], "climb");
  check(iris["descent"], {0, 0, -iris["descent"]["speed_mps"].get<double>()}, tol["measured_descent_rel"], "descent");
  expect_close(power.power_w(Vec3::Zero(), Vec3::Zero()), iris["hover_model_w"], "hover");
}
