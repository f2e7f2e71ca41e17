#include "uavplan/optim/gepso.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "uavplan/optim/particle_swarm.hpp"

namespace uavplan::optim {

double GepsoParams::psi() const { return 2.0 / std::abs(2.0 - (phi2 - phi3) * (phi2 - phi3) - 5.0 * (phi2 + phi3)); }

GepsoParams GepsoParams::from(const std::map<std::string, double>& o) {
  reject_unknown_params(
      o,
      {"omega1", "omega2", "omega3", "omega4", "omega5", "alpha1", "alpha2", "alpha3", "phi1", "phi2", "phi3", "phi4",
       "gamma", "omega_min", "omega_max", "init_line", "vrand_decay", "refine_evals", "vrand_peer"},
      "gepso");
  GepsoParams p;
  p.omega1 = take_param(o, "omega1", p.omega1);
  p.omega2 = take_param(o, "omega2", p.omega2);
  p.omega3 = take_param(o, "omega3", p.omega3);
  p.omega4 = take_param(o, "omega4", p.omega4);
  p.omega5 = take_param(o, "omega5", p.omega5);
  p.alpha1 = take_param(o, "alpha1", p.alpha1);
  p.alpha2 = take_param(o, "alpha2", p.alpha2);
  p.alpha3 = take_param(o, "alpha3", p.alpha3);
  p.phi1 = take_param(o, "phi1", p.phi1);
  p.phi2 = take_param(o, "phi2", p.phi2);
  p.phi3 = take_param(o, "phi3", p.phi3);
  p.phi4 = take_param(o, "phi4", p.phi4);
  p.gamma = take_param(o, "gamma", p.gamma);
  p.omega_min = take_param(o, "omega_min", p.omega_min);
  p.omega_max = take_param(o, "omega_max", p.omega_max);
  p.init_line = take_param(o, "init_line", p.init_line);
  p.vrand_decay = take_param(o, "vrand_decay", p.vrand_decay);
  p.refine_evals = take_param(o, "refine_evals", p.refine_evals);
  p.vrand_peer = take_param(o, "vrand_peer", p.vrand_peer);
  if (p.vrand_peer != 0 && p.vrand_peer != 1) throw std::invalid_argument("gepso: vrand_peer must be 0 or 1");
  if (p.init_line < 0 || p.init_line > 1) throw std::invalid_argument("gepso: init_line must be in [0, 1]");
  if (p.refine_evals < 0) throw std::invalid_argument("gepso: refine_evals must not be negative");
  if (!(p.omega_min <= p.omega_max)) throw std::invalid_argument("gepso: omega_min must not exceed omega_max");
  if (!std::isfinite(p.psi())) throw std::invalid_argument("gepso: phi2 and phi3 give an infinite psi (Eq. 19)");
  return p;
}

namespace {

class GepsoSwarm final : public ParticleSwarm {
 public:
  GepsoSwarm(const Problem& problem, const SwarmSettings& s, const GepsoParams& p)
      : ParticleSwarm(problem, s.particles, s.seed),
        p_(p),
        psi_(p.psi()),
        omega1_(p.omega1),
        iterations_(s.iterations) {
    initialise(p_.gamma, p_.init_line);
    history_.push_back(global_best_cost());  // f(p_g^0)
  }

 private:
  void update_velocity(std::size_t i) override {
    // p_rand: the personal best of another particle, drawn uniformly.
    std::size_t other = rng_.index(n_ - 1);
    if (other >= i) ++other;
    const double* xi = x(i);
    const double* pi = personal_best(i);
    const double* pg = global_best();
    const double* pr = personal_best(other);
    double* vi = v(i);
    const double c2 = p_.omega2 * p_.phi1, c3 = p_.omega3 * p_.alpha1 * p_.phi2;
    const double c4 = p_.omega4 * p_.alpha2 * p_.phi3;
    const double c5 = p_.omega5 * p_.alpha3 * p_.phi4 * random_velocity_scale_;
    // The peer reading: particle `peer` != i, drawn independently of p_rand's.
    std::size_t peer = 0;
    if (p_.vrand_peer != 0) {
      peer = rng_.index(n_ - 1);
      if (peer >= i) ++peer;
    }
    const double* v_peer = p_.vrand_peer != 0 ? &previous_v_[peer * dim_] : nullptr;
    for (std::size_t d = 0; d < dim_; ++d) {
      const double r1 = rng_.uniform(), r2 = rng_.uniform(), r3 = rng_.uniform(), r4 = rng_.uniform();
      const double v_rand = v_peer ? v_peer[d] : rng_.uniform(-vmax_[d], vmax_[d]);
      vi[d] = psi_ * (omega1_ * vi[d] + c2 * r1 * (pi[d] - xi[d]) + c3 * r2 * (pg[d] - xi[d]) +
                      c4 * r3 * (pr[d] - xi[d]) + c5 * r4 * v_rand);
    }
  }

  // v^{t-1} of every particle, before this iteration changes any.
  void before_iteration() override {
    if (p_.vrand_peer == 0) return;
    previous_v_.resize(n_ * dim_);
    for (std::size_t k = 0; k < n_; ++k) std::copy_n(v(k), dim_, &previous_v_[k * dim_]);
  }

  // Eq. 20 with the clamp reading of optimizers.md: after iteration t,
  // omega1 moves by t (omega_max - omega_min) / T times f(p_g^{t-1}) - f(p_g^{t-2}).
  void after_iteration(int t) override {
    history_.push_back(global_best_cost());  // f(p_g^t)
    if (p_.vrand_decay > 0) random_velocity_scale_ = std::max(0.0, 1.0 - static_cast<double>(t) / iterations_);
    if (t == iterations_ && p_.refine_evals > 0) refine_global_best(static_cast<std::size_t>(p_.refine_evals));
    if (t < 2) return;
    const double diff = history_[static_cast<std::size_t>(t - 1)] - history_[static_cast<std::size_t>(t - 2)];
    if (!std::isfinite(diff)) return;
    const double rate = (p_.omega_max - p_.omega_min) / iterations_;
    omega1_ = std::clamp(omega1_ - rate * t * diff, p_.omega_min, p_.omega_max);
  }

  GepsoParams p_;
  double psi_;
  double omega1_;
  double random_velocity_scale_ = 1;
  int iterations_;
  std::vector<double> history_;     // f(p_g^t), t = 0, 1, ...
  std::vector<double> previous_v_;  // the peer reading's velocities of t-1
};

}  // namespace

void Gepso::check_params(const std::map<std::string, double>& params) const { (void)GepsoParams::from(params); }

std::unique_ptr<Swarm> Gepso::make_swarm(const Problem& problem, const SwarmSettings& settings) const {
  return std::make_unique<GepsoSwarm>(problem, settings, GepsoParams::from(settings.params));
}

}  // namespace uavplan::optim
