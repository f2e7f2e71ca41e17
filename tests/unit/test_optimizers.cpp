// optimizers.md: each algorithm converges on sphere and Rastrigin in 10-D,
// seeds repeat bit for bit, Table 1 gives psi = 2 / 20.75.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_functions.hpp"
#include "uavplan/optim/gepso.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/optim/run.hpp"

using namespace uavplan;

namespace {

optim::RunResult run(const std::string& name, const optim::Problem& p, std::uint64_t seed, int iterations = 300,
                     std::map<std::string, double> params = {}) {
  optim::SwarmSettings s;
  s.particles = 50;
  s.iterations = iterations;
  s.seed = seed;
  s.params = std::move(params);
  return optim::run_swarm(*optim::find_algorithm(name), p, s, {});
}

struct Thresholds {
  const char* name;
  double sphere;     // a random search of the same budget reaches about 5
  double rastrigin;  // ... and about 60
};

void PrintTo(const Thresholds& t, std::ostream* os) { *os << t.name; }

// GEPSO as optimizers.md reads it keeps an undamped random velocity term
// (a5 v_rand), so it settles near the optimum rather than on it.
// About twice what each reaches with these seeds (measured: gepso 0.075 and
// 24.6, pso 3.5e-16 and 7.0, theta-pso 1.3e-15 and 3.3, tlbo 0 and 3.1), far
// below what a random search of the same budget reaches (about 5 and 60).
const Thresholds kThresholds[] = {{"gepso", 0.15, 35}, {"pso", 1e-12, 14}, {"theta-pso", 1e-12, 7}, {"tlbo", 1e-12, 7}};

}  // namespace

TEST(Registry, HasTheFourAlgorithmsOfThePaper) {
  EXPECT_EQ(optim::algorithm_names(), (std::vector<std::string>{"gepso", "pso", "theta-pso", "tlbo"}));
  EXPECT_EQ(optim::find_algorithm("simplex"), nullptr);
}

TEST(Gepso, Table1GivesPsiTwoOverTwentyPointSevenFive) { EXPECT_DOUBLE_EQ(optim::GepsoParams{}.psi(), 2.0 / 20.75); }

TEST(Gepso, UnknownOptionIsRejected) {
  EXPECT_THROW(run("gepso", test::Sphere(2), 1, 1, {{"omgea1", 0.5}}), std::invalid_argument);
  EXPECT_NO_THROW(run("gepso", test::Sphere(2), 1, 1, {{"omega1", 0.6}}));
}

class Convergence : public testing::TestWithParam<Thresholds> {};

TEST_P(Convergence, Sphere10D) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto r = run(GetParam().name, test::Sphere(10), seed);
    EXPECT_LT(r.best.cost, GetParam().sphere) << "seed " << seed;
    EXPECT_EQ(r.convergence.size(), 300u);
    for (std::size_t t = 1; t < r.convergence.size(); ++t) ASSERT_LE(r.convergence[t], r.convergence[t - 1]);
  }
}

TEST_P(Convergence, Rastrigin10D) {
  double sum = 0;
  for (std::uint64_t seed : {1, 2, 3}) sum += run(GetParam().name, test::Rastrigin(10), seed).best.cost;
  EXPECT_LT(sum / 3, GetParam().rastrigin);
}

TEST_P(Convergence, SameSeedIsBitIdenticalAnotherSeedIsNot) {
  const auto a = run(GetParam().name, test::Rastrigin(10), 7, 50);
  const auto b = run(GetParam().name, test::Rastrigin(10), 7, 50);
  const auto c = run(GetParam().name, test::Rastrigin(10), 8, 50);
  EXPECT_EQ(a.best.x, b.best.x);
  EXPECT_EQ(a.convergence, b.convergence);
  EXPECT_NE(a.best.x, c.best.x);
}

TEST_P(Convergence, StaysInsideTheBox) {
  const test::Sphere p(5);
  const auto r = run(GetParam().name, p, 3, 20);
  for (double v : r.best.x) {
    EXPECT_GE(v, -5.12);
    EXPECT_LE(v, 5.12);
  }
}

INSTANTIATE_TEST_SUITE_P(All, Convergence, testing::ValuesIn(kThresholds), [](const auto& param_info) {
  std::string n = param_info.param.name;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

TEST(Evaluations, CountedPerAlgorithm) {
  const test::Sphere p(3);
  EXPECT_EQ(run("pso", p, 1, 10).evaluations, 50u + 10 * 50);
  EXPECT_EQ(run("gepso", p, 1, 10).evaluations, 50u + 10 * 50);
  EXPECT_EQ(run("tlbo", p, 1, 10).evaluations, 50u + 10 * 2 * 50);  // two per learner per iteration
}

TEST(Termination, CancelStopsBeforeTheNextIteration) {
  const optim::Termination t;
  t.cancel();
  optim::SwarmSettings s;
  s.particles = 10;
  s.iterations = 100;
  const auto r = optim::run_swarm(*optim::find_algorithm("gepso"), test::Sphere(3), s, t);
  EXPECT_EQ(r.stop, optim::StopReason::canceled);
  EXPECT_EQ(r.iterations_done, 0);
}

TEST(Termination, DeadlineInThePastStopsAtOnce) {
  const optim::Termination t(optim::Termination::Clock::now());
  optim::SwarmSettings s;
  s.particles = 10;
  const auto r = optim::run_swarm(*optim::find_algorithm("tlbo"), test::Sphere(3), s, t);
  EXPECT_EQ(r.stop, optim::StopReason::deadline);
}

namespace {
// A problem that is +inf everywhere but near the origin.
class MostlyInfeasible final : public test::BoxProblem {
 public:
  MostlyInfeasible() : BoxProblem(2, -1, 1) {}
  [[nodiscard]] double evaluate(const double* x) const override {
    return x[0] * x[0] + x[1] * x[1] < 0.5 ? x[0] * x[0] + x[1] * x[1] : std::numeric_limits<double>::infinity();
  }
};
}  // namespace

TEST(Infinity, IsWorseThanEveryFiniteCost) {
  for (const auto& name : optim::algorithm_names()) {
    const auto r = run(name, MostlyInfeasible(), 1, 30);
    EXPECT_TRUE(std::isfinite(r.best.cost)) << name;
  }
}

// optimizers.md: the two readings of GEPSO's v_rand. The peer reading (a
// particle's velocity of t-1, a snapshot taken before the iteration) is a
// different algorithm from the uniform one, and as reproducible. What each
// reaches is measured in docs/results.md (here the peer reading stagnates:
// its random term dies with the velocities).
TEST(GepsoReadings, ThePeerReadingIsItsOwnAndReproducible) {
  const auto peer = run("gepso", test::Sphere(10), 1, 100, {{"vrand_peer", 1}});
  const auto again = run("gepso", test::Sphere(10), 1, 100, {{"vrand_peer", 1}});
  const auto uniform = run("gepso", test::Sphere(10), 1, 100);
  EXPECT_EQ(peer.convergence, again.convergence);
  EXPECT_NE(peer.convergence, uniform.convergence);
  std::printf("10-D sphere, 50 x 100: peer %.3g, uniform %.3g\n", peer.best.cost, uniform.best.cost);
  EXPECT_THROW(run("gepso", test::Sphere(2), 1, 1, {{"vrand_peer", 0.5}}), std::invalid_argument);
}
