#pragma once
// A local refinement: compass (pattern) search in the box, deterministic.
#include "uavplan/optim/problem.hpp"

namespace uavplan::optim {

/// From `start`, tries +-step along each dimension in turn, keeps every
/// improvement, halves the step after a sweep without one; stops after
/// `budget` evaluations or when the step is below 1e-6 of the box. Adds the
/// evaluations it made to `used`.
Candidate compass_search(const Problem& problem, Candidate start, std::size_t budget, std::size_t& used);

}  // namespace uavplan::optim
