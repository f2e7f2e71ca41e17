#pragma once
// Golden-section search for the least value of a unimodal function of one
// variable: the speed choices of the energy model and the planner.
#include <utility>

namespace uavplan::optim {

/// Narrows [lo, hi] to `tolerance` around the least f and updates the best
/// known point (x, fx) with any lower point it evaluated; x is kept when none
/// is lower, so a caller may pass its current value and f there.
template <class F>
void golden_section(F&& f, double lo, double hi, double tolerance, double& x, double& fx) {
  constexpr double kRatio = 0.6180339887498949;  // (sqrt(5) - 1) / 2
  double a = lo, b = hi;
  double x1 = b - kRatio * (b - a), x2 = a + kRatio * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 200 && b - a > tolerance; ++i) {
    if (f1 <= f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - kRatio * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + kRatio * (b - a), f2 = f(x2);
    }
  }
  for (const auto& [xi, fi] : {std::pair{x1, f1}, std::pair{x2, f2}})
    if (fi < fx) x = xi, fx = fi;
}

}  // namespace uavplan::optim
