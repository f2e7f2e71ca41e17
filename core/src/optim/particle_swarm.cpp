#include "uavplan/optim/particle_swarm.hpp"

#include "uavplan/optim/compass_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace uavplan::optim {

ParticleSwarm::ParticleSwarm(const Problem& search, std::size_t particles, std::uint64_t seed)
    : search_(search), n_(particles), dim_(search.dimension()), rng_(seed) {
  if (particles < 2) throw std::invalid_argument("a swarm needs at least 2 particles");
  for (std::size_t d = 0; d < dim_; ++d) vmax_.push_back(0.2 * (search.upper()[d] - search.lower()[d]));
  x_.resize(n_ * dim_);
  v_.resize(n_ * dim_);
  pbest_f_.resize(n_);
}

double ParticleSwarm::evaluate(const double* position) {
  ++evaluations_;
  const double f = search_.evaluate(position);
  return std::isnan(f) ? std::numeric_limits<double>::infinity() : f;
}

void ParticleSwarm::to_problem(const double* search, double* out) const { std::copy_n(search, dim_, out); }
void ParticleSwarm::from_problem(const double* problem, double* out) const { std::copy_n(problem, dim_, out); }

void ParticleSwarm::initialise(double gamma, double guess_spread) {
  const auto& lb = search_.lower();
  const auto& ub = search_.upper();
  std::vector<double> guess = guess_spread > 0 ? search_.initial_guess() : std::vector<double>{};
  if (!guess.empty()) {
    std::vector<double> mapped(dim_);
    from_problem(guess.data(), mapped.data());
    guess = std::move(mapped);
  }
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::size_t d = 0; d < dim_; ++d) {
      const double span = ub[d] - lb[d];
      x(i)[d] = guess.empty() ? lb[d] + rng_.uniform() * span
                              : std::clamp(guess[d] + guess_spread * span * rng_.uniform(-1, 1), lb[d], ub[d]);
      v(i)[d] = gamma * rng_.uniform(-vmax_[d], vmax_[d]);
    }
  }
  pbest_x_ = x_;
  for (std::size_t i = 0; i < n_; ++i) pbest_f_[i] = evaluate(x(i));
  update_global_best();
}

void ParticleSwarm::update_global_best() {
  gbest_index_ = static_cast<std::size_t>(std::min_element(pbest_f_.begin(), pbest_f_.end()) - pbest_f_.begin());
  if (best_.x.empty() || global_best_cost() < best_.cost) {
    best_.cost = global_best_cost();
    best_.x.resize(dim_);
    to_problem(global_best(), best_.x.data());
  }
}

void ParticleSwarm::iterate() {
  before_iteration();
  const auto& lb = search_.lower();
  const auto& ub = search_.upper();
  for (std::size_t i = 0; i < n_; ++i) {
    update_velocity(i);
    double* xi = x(i);
    double* vi = v(i);
    for (std::size_t d = 0; d < dim_; ++d) {
      vi[d] = std::clamp(vi[d], -vmax_[d], vmax_[d]);
      xi[d] += vi[d];
      if (xi[d] < lb[d] || xi[d] > ub[d]) {
        xi[d] = std::clamp(xi[d], lb[d], ub[d]);
        vi[d] = 0;
      }
    }
    const double f = evaluate(xi);
    if (f < pbest_f_[i]) {
      pbest_f_[i] = f;
      std::copy_n(xi, dim_, &pbest_x_[i * dim_]);
    }
  }
  // Synchronous: during an iteration every particle sees p_g^{t-1}.
  update_global_best();
  after_iteration(++iteration_);
}

void ParticleSwarm::refine_global_best(std::size_t budget) {
  Candidate start{{global_best(), global_best() + dim_}, global_best_cost()};
  if (!std::isfinite(start.cost)) return;
  std::size_t used = 0;
  const Candidate refined = compass_search(search_, std::move(start), budget, used);
  evaluations_ += used;
  if (refined.cost < pbest_f_[gbest_index_]) {
    std::copy(refined.x.begin(), refined.x.end(), &pbest_x_[gbest_index_ * dim_]);
    pbest_f_[gbest_index_] = refined.cost;
    update_global_best();
  }
}

std::vector<Candidate> ParticleSwarm::best_members(std::size_t count) const {
  std::vector<std::size_t> order(n_);
  std::iota(order.begin(), order.end(), 0);
  count = std::min(count, n_);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count), order.end(),
                    [&](std::size_t a, std::size_t b) { return pbest_f_[a] < pbest_f_[b]; });
  std::vector<Candidate> out(count);
  for (std::size_t k = 0; k < count; ++k) {
    out[k].cost = pbest_f_[order[k]];
    out[k].x.resize(dim_);
    to_problem(personal_best(order[k]), out[k].x.data());
  }
  return out;
}

void ParticleSwarm::replace_worst(const std::vector<Candidate>& incoming) {
  std::vector<std::size_t> order(n_);
  std::iota(order.begin(), order.end(), 0);
  // Worst first; a stable order keeps the result reproducible on ties.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pbest_f_[a] > pbest_f_[b]; });
  for (std::size_t k = 0; k < std::min(incoming.size(), n_); ++k) {
    if (incoming[k].x.size() != dim_) throw std::invalid_argument("migrant of the wrong dimension");
    const std::size_t i = order[k];
    from_problem(incoming[k].x.data(), x(i));
    std::copy_n(x(i), dim_, &pbest_x_[i * dim_]);
    pbest_f_[i] = std::isnan(incoming[k].cost) ? std::numeric_limits<double>::infinity() : incoming[k].cost;
  }
  update_global_best();
}

double take_param(const std::map<std::string, double>& params, const std::string& key, double fallback) {
  const auto it = params.find(key);
  return it == params.end() ? fallback : it->second;
}

bool is_seeding_option(const std::string& name) {
  return name == "seed_routes" || name == "seed_jitter_m" || name == "repair_band" || name == "margin" ||
         name == "prune_waypoints" || name == "route_candidates";
}

void reject_unknown_params(const std::map<std::string, double>& params, std::initializer_list<const char*> known,
                           const std::string& algorithm) {
  for (const auto& [key, value] : params) {
    if (is_seeding_option(key)) {  // every algorithm takes them: the planning layer seeds it
      if (!(value >= 0 && value <= (key == "seed_jitter_m" ? 100.0 : 1.0)))
        throw std::invalid_argument(
            algorithm + ": option '" + key + "' out of range (seed_routes: 0..1, " +
            "seed_jitter_m: 0..100, repair_band, margin, prune_waypoints and route_candidates: 0 or 1)");
      continue;
    }
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      throw std::invalid_argument(
          algorithm + ": unknown option '" + key + "' (known: " + list + (list.empty() ? "" : ", ") +
          "seed_routes, seed_jitter_m, repair_band, margin, prune_waypoints, route_candidates)");
    }
    if (!std::isfinite(value)) throw std::invalid_argument(algorithm + ": option '" + key + "' is not finite");
  }
}

}  // namespace uavplan::optim
