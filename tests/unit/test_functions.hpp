#pragma once
// Classic test functions for the optimisers, as optim::Problem.
#include <cmath>
#include <numbers>
#include <vector>

#include "uavplan/optim/problem.hpp"

namespace uavplan::test {

class BoxProblem : public optim::Problem {
 public:
  BoxProblem(std::size_t dim, double lo, double hi) : lower_(dim, lo), upper_(dim, hi) {}
  [[nodiscard]] std::size_t dimension() const override { return lower_.size(); }
  [[nodiscard]] const std::vector<double>& lower() const override { return lower_; }
  [[nodiscard]] const std::vector<double>& upper() const override { return upper_; }

 private:
  std::vector<double> lower_, upper_;
};

/// Sum of squares; minimum 0 at the origin.
class Sphere final : public BoxProblem {
 public:
  explicit Sphere(std::size_t dim) : BoxProblem(dim, -5.12, 5.12) {}
  [[nodiscard]] double evaluate(const double* x) const override {
    double s = 0;
    for (std::size_t d = 0; d < dimension(); ++d) s += x[d] * x[d];
    return s;
  }
};

/// Rastrigin; minimum 0 at the origin, a local minimum near every integer point.
class Rastrigin final : public BoxProblem {
 public:
  explicit Rastrigin(std::size_t dim) : BoxProblem(dim, -5.12, 5.12) {}
  [[nodiscard]] double evaluate(const double* x) const override {
    double s = 10.0 * static_cast<double>(dimension());
    for (std::size_t d = 0; d < dimension(); ++d) s += x[d] * x[d] - 10.0 * std::cos(2 * std::numbers::pi * x[d]);
    return s;
  }
};

}  // namespace uavplan::test
