#pragma once
// The only randomness an algorithm may use (optimizers.md): one mt19937_64 per
// swarm, and our own [0, 1) mapping so results do not depend on the standard
// library's distribution implementation.
#include <cstdint>
#include <random>

namespace uavplan::optim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0.
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(uniform() * static_cast<double>(n)); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace uavplan::optim
