#include "uavplan/optim/pso.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "uavplan/optim/particle_swarm.hpp"

namespace uavplan::optim {

namespace {

struct PsoParams {
  double omega = 0.7298, phi1 = 1.49618, phi2 = 1.49618, gamma = 0.9;

  static PsoParams from(const std::map<std::string, double>& o, const std::string& algorithm) {
    reject_unknown_params(o, {"omega", "phi1", "phi2", "gamma"}, algorithm);
    PsoParams p;
    p.omega = take_param(o, "omega", p.omega);
    p.phi1 = take_param(o, "phi1", p.phi1);
    p.phi2 = take_param(o, "phi2", p.phi2);
    p.gamma = take_param(o, "gamma", p.gamma);
    return p;
  }
};

// Eq. 17 in whatever space the swarm moves in.
class PsoSwarm : public ParticleSwarm {
 public:
  PsoSwarm(const Problem& search, const SwarmSettings& s, const PsoParams& p)
      : ParticleSwarm(search, s.particles, s.seed), p_(p) {}

  void start() { initialise(p_.gamma); }

 private:
  void update_velocity(std::size_t i) override {
    const double* xi = x(i);
    const double* pi = personal_best(i);
    const double* pg = global_best();
    double* vi = v(i);
    for (std::size_t d = 0; d < dim_; ++d) {
      const double r1 = rng_.uniform(), r2 = rng_.uniform();
      vi[d] = p_.omega * vi[d] + p_.phi1 * r1 * (pi[d] - xi[d]) + p_.phi2 * r2 * (pg[d] - xi[d]);
    }
  }

  PsoParams p_;
};

// The problem seen through phase angles theta in [-pi/2, pi/2]:
// x = ((ub - lb) sin(theta) + ub + lb) / 2.
class AngleProblem final : public Problem {
 public:
  explicit AngleProblem(const Problem& inner)
      : inner_(inner),
        lower_(inner.dimension(), -std::numbers::pi / 2),
        upper_(inner.dimension(), std::numbers::pi / 2) {}

  [[nodiscard]] std::size_t dimension() const override { return inner_.dimension(); }
  [[nodiscard]] const std::vector<double>& lower() const override { return lower_; }
  [[nodiscard]] const std::vector<double>& upper() const override { return upper_; }
  [[nodiscard]] double evaluate(const double* theta) const override {
    thread_local std::vector<double> x;
    x.resize(dimension());
    to_x(theta, x.data());
    return inner_.evaluate(x.data());
  }
  void to_x(const double* theta, double* x) const {
    const auto& lb = inner_.lower();
    const auto& ub = inner_.upper();
    for (std::size_t d = 0; d < dimension(); ++d) x[d] = ((ub[d] - lb[d]) * std::sin(theta[d]) + ub[d] + lb[d]) / 2;
  }
  void to_theta(const double* x, double* theta) const {
    const auto& lb = inner_.lower();
    const auto& ub = inner_.upper();
    for (std::size_t d = 0; d < dimension(); ++d) {
      const double span = ub[d] - lb[d];
      theta[d] = span > 0 ? std::asin(std::clamp((2 * x[d] - ub[d] - lb[d]) / span, -1.0, 1.0)) : 0.0;
    }
  }

 private:
  const Problem& inner_;
  std::vector<double> lower_, upper_;
};

// theta-PSO owns its angle view of the problem; members are handed out and
// taken in in the problem's own space, so islands of any algorithm mix.
class ThetaPsoSwarm final : public PsoSwarm {
 public:
  ThetaPsoSwarm(std::unique_ptr<AngleProblem> angles, const SwarmSettings& s, const PsoParams& p)
      : PsoSwarm(*angles, s, p), angles_(std::move(angles)) {}

 private:
  void to_problem(const double* theta, double* out) const override { angles_->to_x(theta, out); }
  void from_problem(const double* x, double* out) const override { angles_->to_theta(x, out); }

  std::unique_ptr<AngleProblem> angles_;
};

}  // namespace

void Pso::check_params(const std::map<std::string, double>& params) const { (void)PsoParams::from(params, "pso"); }
void ThetaPso::check_params(const std::map<std::string, double>& params) const {
  (void)PsoParams::from(params, "theta-pso");
}

std::unique_ptr<Swarm> Pso::make_swarm(const Problem& problem, const SwarmSettings& settings) const {
  auto swarm = std::make_unique<PsoSwarm>(problem, settings, PsoParams::from(settings.params, "pso"));
  swarm->start();
  return swarm;
}

std::unique_ptr<Swarm> ThetaPso::make_swarm(const Problem& problem, const SwarmSettings& settings) const {
  auto angles = std::make_unique<AngleProblem>(problem);
  auto swarm =
      std::make_unique<ThetaPsoSwarm>(std::move(angles), settings, PsoParams::from(settings.params, "theta-pso"));
  swarm->start();  // after construction: to_problem must already be theta's
  return swarm;
}

}  // namespace uavplan::optim
