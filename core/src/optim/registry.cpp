#include "uavplan/optim/registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>

#include "uavplan/optim/gepso.hpp"
#include "uavplan/optim/pso.hpp"
#include "uavplan/optim/tlbo.hpp"

namespace uavplan::optim {

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const Algorithm>> by_name;

  Registry() {
    // The built-in algorithms: a new one is one line here.
    for (std::shared_ptr<const Algorithm> a : std::initializer_list<std::shared_ptr<const Algorithm>>{
             std::make_shared<Gepso>(), std::make_shared<Pso>(), std::make_shared<ThetaPso>(),
             std::make_shared<Tlbo>()})
      by_name[a->name()] = a;
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

std::shared_ptr<const Algorithm> find_algorithm(const std::string& name) {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  const auto it = r.by_name.find(name);
  return it == r.by_name.end() ? nullptr : it->second;
}

std::vector<std::string> algorithm_names() {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, algorithm] : r.by_name) names.push_back(name);
  return names;
}

void register_algorithm(std::shared_ptr<const Algorithm> algorithm) {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  r.by_name[algorithm->name()] = std::move(algorithm);
}

}  // namespace uavplan::optim
