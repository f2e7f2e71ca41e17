// The momentum energy model (cost-model.md 4c-4e) beyond the conformance
// vectors: the inflow root, the wind's convention, and the optimiser's
// tabulated power against the exact profile.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mission_fixture.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/cost/energy_model.hpp"
#include "uavplan/cost/momentum_power.hpp"
#include "uavplan/planning/energy_optimum.hpp"
#include "uavplan/planning/speed_choice.hpp"

using namespace uavplan;

namespace {

double inflow(double v, double u_t, double u_p, double v_h2) { return v * std::hypot(u_p, u_t + v) - v_h2; }

// Random paths with climbs, descents, level runs, short and zero-length
// segments: the awkward cases of the profile.
Path random_path(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Path p{{2, 2, 2}};
  const int n = 2 + static_cast<int>(u(rng) * 12);
  for (int i = 0; i < n; ++i) {
    const double kind = u(rng);
    Vec3 next = p.back();
    if (kind < 0.1)
      ;  // zero length
    else if (kind < 0.25)
      next += Vec3(0.3 * u(rng), 0.3 * u(rng), 0.1 * u(rng));  // short
    else if (kind < 0.4)
      next.z() = 20 * u(rng);  // steep
    else
      next = Vec3(40 * u(rng), 30 * u(rng), next.z() + (u(rng) - 0.5) * 3);
    p.push_back(next);
  }
  return p;
}

}  // namespace

TEST(Momentum, InducedVelocityIsTheLargestRoot) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 20000; ++trial) {
    const double u_t = (u(rng) - 0.6) * 40, u_p = u(rng) * 20, v_h2 = 1 + u(rng) * 60;
    const double v = cost::MomentumPower::induced_velocity(u_t, u_p, v_h2);
    ASSERT_GT(v, 0);
    // A root, to rounding: f changes sign within a few ulps of v.
    const double scale = std::abs(v) * 1e-12 + 1e-300;
    ASSERT_LE(inflow(v - scale, u_t, u_p, v_h2), 0) << u_t << " " << u_p << " " << v_h2;
    ASSERT_GE(inflow(v + scale, u_t, u_p, v_h2), 0) << u_t << " " << u_p << " " << v_h2;
    // The largest: no sign change between v and far beyond it.
    for (double w = v * 1.001 + 1e-9; w < v + 50; w += 0.37) ASSERT_GT(inflow(w, u_t, u_p, v_h2), 0);
  }
}

TEST(Momentum, InducedVelocityPicksTheLargestOfThreeRoots) {
  // Windmill state with u_p small: f rises, falls and rises again on (0, -u_t).
  const double u_t = -20, u_p = 0.5, v_h2 = 9.999;
  const double v = cost::MomentumPower::induced_velocity(u_t, u_p, v_h2);
  EXPECT_NEAR(inflow(v, u_t, u_p, v_h2), 0, 1e-9);
  EXPECT_GT(v, 19);  // the root by the local minimum at v ~ 20, not the one near 0.25
}

TEST(Momentum, WindBlowsFromWhereItsDirectionSays) {
  mission::Wind w{4, 90};  // from the east
  EXPECT_NEAR(w.velocity().x(), -4, 1e-12);
  EXPECT_NEAR(w.velocity().y(), 0, 1e-12);
  w.from_deg = 0;  // from the north
  EXPECT_NEAR(w.velocity().y(), -4, 1e-12);
}

// The tables are within 1e-4 of the exact profile in calm air, 1e-3 in wind
// (the heading's bilinear interpolation of the ramps; power_table.hpp).
TEST(Momentum, TabulatedObjectiveIsCloseToTheExactProfile) {
  for (const bool windy : {false, true})
    for (const bool ranged : {false, true}) {
      auto m = test::flat_mission();
      if (windy) m.wind = {6, 250};
      if (ranged) m.vehicle.speed_range = mission::SpeedRange{1, 15};
      const cost::EnergyModel energy(m.vehicle, m.wind);
      std::mt19937_64 rng(11);
      double worst = 0;
      for (int trial = 0; trial < 3000; ++trial) {
        const Path p = random_path(rng);
        std::vector<double> lengths, speeds;
        double length = 0;
        for (std::size_t j = 0; j + 1 < p.size(); ++j) {
          lengths.push_back((p[j + 1] - p[j]).norm());
          length += lengths.back();
          speeds.push_back(lengths.back() > 0 ? energy.planned_speed((p[j + 1] - p[j]) / lengths.back()) : 1.0);
        }
        const double exact = energy.fly(p, speeds).energy_j;
        const double fast = energy.objective_energy_j(p.data(), lengths.data(), p.size(), length);
        if (exact > 0) worst = std::max(worst, std::abs(fast / exact - 1));
        ASSERT_NEAR(fast, exact, (windy ? 1e-3 : 1e-4) * exact)
            << "trial " << trial << " windy " << windy << " ranged " << ranged;
      }
      RecordProperty(std::string("worst_relative_error_") + (windy ? "wind" : "calm") + (ranged ? "_range" : ""),
                     std::to_string(worst));
      std::printf("windy %d ranged %d: worst relative error %.2e\n", windy, ranged, worst);
    }
}

TEST(Momentum, PlannedSpeedIsTheBestRangeSpeedWithinTheLimits) {
  auto m = test::flat_mission();
  m.vehicle.speed_range = mission::SpeedRange{1, 15};
  const cost::EnergyModel calm(m.vehicle);
  const Vec3 east(1, 0, 0);
  const double best = calm.planned_speed(east);
  // Least energy per metre: P(v)/v is higher a little either side.
  const auto per_metre = [&](double s) { return calm.momentum()->cruise_power_w(east, s) / s; };
  EXPECT_LT(per_metre(best), per_metre(best - 0.3));
  EXPECT_LT(per_metre(best), per_metre(best + 0.3));
  EXPECT_GT(best, 8);
  EXPECT_LT(best, 15);
  // Into a headwind the best ground speed is lower than downwind, and the
  // airspeed limit binds downwind of a strong wind.
  m.wind = {8, 90};  // from the east: blows west
  const cost::EnergyModel windy(m.vehicle, m.wind);
  EXPECT_LT(windy.planned_speed(east), windy.planned_speed(-east));
  m.vehicle.airspeed_max_mps = 10;
  m.vehicle.speed_range = mission::SpeedRange{1, 10};
  const cost::EnergyModel limited(m.vehicle, m.wind);
  const double s = limited.planned_speed(east);
  EXPECT_LE((s * east - m.wind.velocity()).norm(), 10 + 1e-9);
}

// The energy reference of `uavplan optimum` (energy_optimum.hpp).
TEST(EnergyOptimum, AnOpenFieldIsTheStraightLineAtTheBestSpeed) {
  auto m = test::flat_mission();
  m.vehicle.speed_range = mission::SpeedRange{1, 15};
  const auto opt = planning::energy_optimum(m);
  ASSERT_TRUE(opt.has_value());
  const auto& best = opt->best();
  EXPECT_EQ(best.path.size(), 2u);
  const double length = (m.goal - m.start).norm();
  EXPECT_NEAR(best.length_m, length, 1e-9);
  // Cruise energy: the length at the least energy per metre, found by a scan here.
  const cost::MomentumFlight flight(m.vehicle, Vec3::Zero());
  double e_star = 1e9;
  for (double v = 1; v <= 15; v += 0.001) e_star = std::min(e_star, flight.cruise_power_w(Vec3::UnitX(), v) / v);
  EXPECT_NEAR(best.cruise_energy_j, length * e_star, 1e-3 * length * e_star);
  // Flown, the start and the stop cost more than cruising all the way.
  EXPECT_GT(best.flown_energy_j, best.cruise_energy_j);
}

TEST(EnergyOptimum, ConvergesAroundTreesAndBeatsEveryPathItWasGiven) {
  auto m = test::flat_mission();
  m.vehicle.autopilot = mission::Autopilot::trapezoid;  // the optimum of 4c's profile along the polyline
  m.vehicle.speed_range = mission::SpeedRange{1, 15};
  test::add_cylinder(m, 20, 15, 3, 8);
  test::add_cylinder(m, 12, 8, 2, 8);
  test::add_cylinder(m, 29, 22, 2, 8);
  const auto opt = planning::energy_optimum(m, 256);
  ASSERT_TRUE(opt.has_value());
  ASSERT_GE(opt->steps.size(), 5u);  // K = 8 .. 128 at least
  const auto& last = opt->steps.back();
  const auto& before = opt->steps[opt->steps.size() - 2];
  EXPECT_LT(std::abs(last.cruise_energy_j / before.cruise_energy_j - 1), 2e-3) << "not converging";
  // Its route is clear of the trees and flown within the limits.
  const cost::CostModel cost(m);
  const auto b = cost.breakdown(opt->best().path, opt->best().speeds);
  EXPECT_TRUE(b.collision_free);
  EXPECT_TRUE(b.within_limits);
  EXPECT_NEAR(b.energy_J, opt->best().flown_energy_j, 1e-9 * b.energy_J);
  // A detour the other way round costs more.
  const Path around{m.start, {2, 28, 2}, m.goal};
  EXPECT_GT(cost.energy().fly(around, planning::optimise_speeds(cost, around)).energy_j, opt->best().flown_energy_j);
}

TEST(EnergyOptimum, AppliesToTheMomentumModelOnFlatTerrainOnly) {
  auto m = test::flat_mission();
  m.vehicle.energy.model = mission::EnergyModelKind::paper;
  EXPECT_FALSE(planning::energy_optimum(m).has_value());
}
