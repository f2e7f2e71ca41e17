// The energy model (cost-model.md section 4): hand-computed paths, and the
// closed form against the spec's literal sample loop.
#include <gtest/gtest.h>

#include <random>

#include "mission_fixture.hpp"
#include "uavplan/cost/paper_energy.hpp"

using namespace uavplan;

namespace {
mission::EnergyParams solo() { return {}; }  // 222 W, alpha 0.2, beta 2, dt 0.2
}  // namespace

TEST(Energy, StraightPathWithAShortLastStep) {
  // L = 6.3 m at 3 m/s, dt 0.2: 10 chords of 0.6 m (v = 3) and one of 0.3 m
  // (v = 1.5, a = -7.5). E = 0.2 (11 * 222 + 0.2 (10 * 9 + 2.25) + 2 * 56.25).
  const cost::PaperEnergy e(solo(), 3.0);
  const Path p{{0, 0, 2}, {6.3, 0, 2}};
  EXPECT_NEAR(e.energy_j(p), 0.2 * (11 * 222 + 0.2 * 92.25 + 2 * 56.25), 1e-9);
  EXPECT_NEAR(e.energy_j_sampled(p), e.energy_j(p), 1e-9);
}

TEST(Energy, ACornerCarriesAcceleration) {
  // V = 2, dt = 0.25 (0.5 m steps), an L of two 0.75 m legs: samples at
  // (0.5, 0), (0.75, 0.25), (0.75, 0.75); v = (2,0), (1,1), (0,2);
  // a_2 = a_3 = (-4, 4). E = 0.25 (3 * 222 + 0.2 * 10 + 2 * 64) = 199.
  mission::EnergyParams params;
  params.dt_s = 0.25;
  const cost::PaperEnergy e(params, 2.0);
  const Path p{{0, 0, 0}, {0.75, 0, 0}, {0.75, 0.75, 0}};
  EXPECT_NEAR(e.energy_j(p), 199.0, 1e-9);
  EXPECT_NEAR(e.energy_j_sampled(p), 199.0, 1e-9);
}

TEST(Energy, ZeroLengthPathCostsNothing) {
  const cost::PaperEnergy e(solo(), 3.0);
  EXPECT_EQ(e.energy_j(Path{{1, 1, 1}, {1, 1, 1}}), 0.0);
  EXPECT_EQ(e.energy_j(Path{{1, 1, 1}}), 0.0);
}

TEST(Energy, ClosedFormMatchesTheSampleLoopOnRandomPaths) {
  const cost::PaperEnergy e(solo(), 3.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0, 40);
  for (int trial = 0; trial < 2000; ++trial) {
    Path p;
    const int n = 2 + trial % 12;
    for (int i = 0; i < n; ++i) {
      // Mix in repeated points and very short legs, the awkward cases.
      if (i > 0 && trial % 5 == 0 && i % 3 == 0)
        p.push_back(p.back());
      else if (i > 0 && trial % 7 == 0)
        p.push_back(p.back() + Vec3(0.05 * u(rng) / 40, 0.3, 0));
      else
        p.emplace_back(u(rng), u(rng), u(rng) / 4);
    }
    const double sampled = e.energy_j_sampled(p);
    ASSERT_NEAR(e.energy_j(p), sampled, 1e-9 * sampled) << "trial " << trial;
  }
}
