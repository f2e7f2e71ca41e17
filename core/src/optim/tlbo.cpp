#include "uavplan/optim/tlbo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "uavplan/optim/particle_swarm.hpp"
#include "uavplan/optim/rng.hpp"

namespace uavplan::optim {

namespace {

class TlboSwarm final : public Swarm {
 public:
  TlboSwarm(const Problem& problem, const SwarmSettings& s)
      : problem_(problem), n_(s.particles), dim_(problem.dimension()), rng_(s.seed) {
    Tlbo{}.check_params(s.params);
    if (n_ < 2) throw std::invalid_argument("tlbo needs at least 2 learners");
    const auto& lb = problem.lower();
    const auto& ub = problem.upper();
    x_.resize(n_ * dim_);
    f_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      for (std::size_t d = 0; d < dim_; ++d) x_[i * dim_ + d] = lb[d] + rng_.uniform() * (ub[d] - lb[d]);
      f_[i] = evaluate(&x_[i * dim_]);
    }
    trial_.resize(dim_);
    mean_.resize(dim_);
    refresh_best();
  }

  void iterate() override {
    teacher_phase();
    learner_phase();
  }
  [[nodiscard]] const Candidate& best() const override { return best_; }
  [[nodiscard]] std::size_t evaluations() const override { return evaluations_; }

  [[nodiscard]] std::vector<Candidate> best_members(std::size_t count) const override {
    const auto order = ranked();
    count = std::min(count, n_);
    std::vector<Candidate> out;
    for (std::size_t k = 0; k < count; ++k)
      out.push_back({{learner(order[k]), learner(order[k]) + dim_}, f_[order[k]]});
    return out;
  }

  void replace_worst(const std::vector<Candidate>& incoming) override {
    const auto order = ranked();
    for (std::size_t k = 0; k < std::min(incoming.size(), n_); ++k) {
      if (incoming[k].x.size() != dim_) throw std::invalid_argument("migrant of the wrong dimension");
      const std::size_t i = order[n_ - 1 - k];
      std::copy(incoming[k].x.begin(), incoming[k].x.end(), learner(i));
      f_[i] = std::isnan(incoming[k].cost) ? std::numeric_limits<double>::infinity() : incoming[k].cost;
    }
    refresh_best();
  }

 private:
  double* learner(std::size_t i) { return &x_[i * dim_]; }
  [[nodiscard]] const double* learner(std::size_t i) const { return &x_[i * dim_]; }

  double evaluate(const double* x) {
    ++evaluations_;
    const double f = problem_.evaluate(x);
    return std::isnan(f) ? std::numeric_limits<double>::infinity() : f;
  }

  [[nodiscard]] std::vector<std::size_t> ranked() const {  // best first, stable on ties
    std::vector<std::size_t> order(n_);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f_[a] < f_[b]; });
    return order;
  }

  void refresh_best() {
    const auto i = static_cast<std::size_t>(std::min_element(f_.begin(), f_.end()) - f_.begin());
    if (best_.x.empty() || f_[i] < best_.cost) best_ = {{learner(i), learner(i) + dim_}, f_[i]};
  }

  // Keeps the trial solution for learner i when it is better.
  void accept_if_better(std::size_t i) {
    const auto& lb = problem_.lower();
    const auto& ub = problem_.upper();
    for (std::size_t d = 0; d < dim_; ++d) trial_[d] = std::clamp(trial_[d], lb[d], ub[d]);
    const double f = evaluate(trial_.data());
    if (f < f_[i]) {
      std::copy(trial_.begin(), trial_.end(), learner(i));
      f_[i] = f;
      if (f < best_.cost) best_ = {trial_, f};
    }
  }

  void teacher_phase() {
    std::fill(mean_.begin(), mean_.end(), 0.0);
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t d = 0; d < dim_; ++d) mean_[d] += learner(i)[d] / static_cast<double>(n_);
    const auto teacher_index = static_cast<std::size_t>(std::min_element(f_.begin(), f_.end()) - f_.begin());
    const std::vector<double> teacher(learner(teacher_index), learner(teacher_index) + dim_);
    for (std::size_t i = 0; i < n_; ++i) {
      const double tf = rng_.uniform() < 0.5 ? 1.0 : 2.0;  // teaching factor in {1, 2}
      for (std::size_t d = 0; d < dim_; ++d) trial_[d] = learner(i)[d] + rng_.uniform() * (teacher[d] - tf * mean_[d]);
      accept_if_better(i);
    }
  }

  void learner_phase() {
    for (std::size_t i = 0; i < n_; ++i) {
      std::size_t j = rng_.index(n_ - 1);
      if (j >= i) ++j;
      const bool i_better = f_[i] < f_[j];
      for (std::size_t d = 0; d < dim_; ++d) {
        const double xi = learner(i)[d], xj = learner(j)[d];
        trial_[d] = xi + rng_.uniform() * (i_better ? xi - xj : xj - xi);
      }
      accept_if_better(i);
    }
  }

  const Problem& problem_;
  std::size_t n_, dim_;
  Rng rng_;
  std::vector<double> x_, f_, trial_, mean_;
  Candidate best_;
  std::size_t evaluations_ = 0;
};

}  // namespace

void Tlbo::check_params(const std::map<std::string, double>& params) const {
  reject_unknown_params(params, {}, "tlbo");
}

std::unique_ptr<Swarm> Tlbo::make_swarm(const Problem& problem, const SwarmSettings& settings) const {
  return std::make_unique<TlboSwarm>(problem, settings);
}

}  // namespace uavplan::optim
