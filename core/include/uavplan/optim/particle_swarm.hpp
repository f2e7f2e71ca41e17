#pragma once
// What GEPSO, PSO and theta-PSO share: positions, velocities, personal and
// global bests, and the common rules of optimizers.md (initialisation,
// velocity and position constriction, synchronous global best).
#include <map>
#include <string>

#include "uavplan/optim/rng.hpp"
#include "uavplan/optim/swarm.hpp"

namespace uavplan::optim {

class ParticleSwarm : public Swarm {
 public:
  void iterate() final;
  [[nodiscard]] const Candidate& best() const final { return best_; }
  [[nodiscard]] std::vector<Candidate> best_members(std::size_t count) const final;
  void replace_worst(const std::vector<Candidate>& incoming) final;
  [[nodiscard]] std::size_t evaluations() const final { return evaluations_; }

 protected:
  /// `search` is the space the particles move in; `to_problem` maps a
  /// search-space position to the caller's problem space (identity but for
  /// theta-PSO) and `from_problem` back.
  ParticleSwarm(const Problem& search, std::size_t particles, std::uint64_t seed);

  /// Initial positions and velocities (common rules), evaluated. With
  /// `guess_spread` > 0 and a problem guess, positions are drawn uniformly
  /// within +-guess_spread of the box size around the guess instead.
  void initialise(double gamma, double guess_spread = 0);

  /// Compass search from the global best with at most `budget` evaluations;
  /// the result replaces that particle's personal best when better.
  void refine_global_best(std::size_t budget);

  /// Writes particle i's new velocity (before constriction) into v(i).
  virtual void update_velocity(std::size_t i) = 0;
  /// Before each iteration's updates (GEPSO's peer v_rand copies the
  /// velocities of t-1 here).
  virtual void before_iteration() {}
  /// After each iteration, with its 1-based number (GEPSO's Eq. 20).
  virtual void after_iteration(int /*t*/) {}
  virtual void to_problem(const double* search, double* out) const;
  virtual void from_problem(const double* problem, double* out) const;

  double* x(std::size_t i) { return &x_[i * dim_]; }
  double* v(std::size_t i) { return &v_[i * dim_]; }
  const double* personal_best(std::size_t i) const { return &pbest_x_[i * dim_]; }
  const double* global_best() const { return personal_best(gbest_index_); }
  [[nodiscard]] double global_best_cost() const { return pbest_f_[gbest_index_]; }

  const Problem& search_;
  std::size_t n_;
  std::size_t dim_;
  std::vector<double> vmax_;
  Rng rng_;

 private:
  double evaluate(const double* position);
  void update_global_best();

  std::vector<double> x_, v_, pbest_x_, pbest_f_;
  std::size_t gbest_index_ = 0;
  Candidate best_;  // in problem space
  std::size_t evaluations_ = 0;
  int iteration_ = 0;
};

/// Reads option `key` from `params` (or `fallback`), and rejects any key not
/// in `known`: a misspelt option is an error, not silently ignored.
double take_param(const std::map<std::string, double>& params, const std::string& key, double fallback);
/// The options every algorithm accepts and leaves to the planning layer:
/// `seed_routes` (share of the particles started on reference routes, 0..1),
/// `seed_jitter_m` (their spread, metres) and `repair_band` (0 or 1: the
/// flight repair of planning/flight_repair.hpp).
bool is_seeding_option(const std::string& name);

void reject_unknown_params(const std::map<std::string, double>& params, std::initializer_list<const char*> known,
                           const std::string& algorithm);

}  // namespace uavplan::optim
