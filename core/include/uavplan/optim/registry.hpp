#pragma once
// Algorithms by name (Nav2's planner ids): chosen per request.
#include <memory>
#include <string>
#include <vector>

#include "uavplan/optim/algorithm.hpp"

namespace uavplan::optim {

/// The algorithm registered as `name`, or nullptr.
std::shared_ptr<const Algorithm> find_algorithm(const std::string& name);
/// Every registered name, sorted.
std::vector<std::string> algorithm_names();
/// Registers an algorithm at run time (e.g. a plug-in); replaces one of the same name.
void register_algorithm(std::shared_ptr<const Algorithm> algorithm);

}  // namespace uavplan::optim
