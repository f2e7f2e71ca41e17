// What the estimator checks of a request, and the one place where what core
// throws becomes a typed error code (Nav2's planner server does it so).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>

#include "convert.hpp"
#include "estimator.hpp"
#include "uavplan/error.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/optim/registry.hpp"
#include "uavplan/planning/planner.hpp"
#include "uavplan/planning/presets.hpp"

namespace uavplan::estimator {

std::optional<dds::Rejection> Estimator::check_alone(msg::PlanRequest& r) const {
  if (auto bad = dds::check_request(r)) return bad;
  apply_default_planner(r);
  const auto algorithm = optim::find_algorithm(str(r.planner().algorithm()));
  if (!algorithm)
    return dds::Rejection{msg::INVALID_PLANNER, "unknown algorithm or preset '" + str(r.planner().algorithm()) + "'"};
  try {  // options are the algorithm's to judge
    std::map<std::string, double> params;
    for (const auto& p : r.planner().params()) params[str(p.name())] = p.value();
    algorithm->check_params(params);
  } catch (...) {
    return dds::Rejection{msg::INVALID_PLANNER, rejection_for(std::current_exception()).message};
  }
  return std::nullopt;
}

std::optional<dds::Rejection> Estimator::check_in_world(const msg::PlanRequest& r, const msg::WorldData& world) const {
  if (auto bad = dds::check_endpoints(r, world)) return bad;
  // The mission file's limits hold for requests too: nothing a sample can
  // carry overflows a sample count or a memory budget downstream.
  try {
    mission::validate_mission(dds::mission_from_request(r, world, 1), "request");
  } catch (...) {
    return rejection_for(std::current_exception());
  }
  return std::nullopt;
}

namespace {
msg::ErrorCode code_for(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::invalid_input:
      return msg::INVALID_REQUEST;
    case ErrorKind::start_outside:
      return msg::START_OUTSIDE_MAP;
    case ErrorKind::goal_outside:
      return msg::GOAL_OUTSIDE_MAP;
    case ErrorKind::start_occupied:
      return msg::START_OCCUPIED;
    case ErrorKind::goal_occupied:
      return msg::GOAL_OCCUPIED;
    case ErrorKind::invalid_planner:
      return msg::INVALID_PLANNER;
    case ErrorKind::no_route:
      return msg::NO_VALID_PATH;
  }
  return msg::INVALID_REQUEST;
}
}  // namespace

dds::Rejection Estimator::rejection_for(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const Error& e) {  // core's one error shape: its kind says the code
    return {code_for(e.kind()), e.what()};
  } catch (const std::invalid_argument& e) {  // an algorithm's options (optim/), a seeding option
    return {msg::INVALID_PLANNER, e.what()};
  } catch (const std::bad_alloc&) {
    return {msg::INVALID_REQUEST, "the request needs more memory than this estimator has"};
  } catch (const std::exception& e) {
    return {msg::INVALID_REQUEST, e.what()};
  }
}

std::string Estimator::planner_name_for(const msg::PlanRequest& r) const {
  const std::string requested = str(r.planner().preset());  // a request may name a preset alone
  return requested.empty() ? default_planner_name_ : requested;
}

std::string Estimator::algorithm_for(const msg::PlanRequest& r) const {
  const std::string named = str(r.planner().algorithm());
  if (!named.empty()) return named;
  const std::string name = planner_name_for(r);
  const planning::Preset* preset = planning::find_preset(name);
  return preset ? preset->algorithm : name;
}

void Estimator::apply_default_planner(msg::PlanRequest& r) const {
  if (!str(r.planner().algorithm()).empty()) return;
  const std::string name = planner_name_for(r);
  if (!planning::find_preset(name)) return r.planner().algorithm(name);
  // The same merge as `uavplan plan --preset`: one answer in process and in the pool.
  mission::PlannerSettings s;
  for (const auto& p : r.planner().params()) s.params[str(p.name())] = p.value();
  s = planning::with_preset(s, name, false);
  r.planner().algorithm(s.algorithm);
  r.planner().preset(s.preset);
  r.planner().params().clear();
  for (const auto& [key, value] : s.params) {
    msg::Param p;
    p.name(key);
    p.value(value);
    r.planner().params().push_back(p);
  }
}

void Estimator::on_set_default(const msg::SetDefaultPlanner& r, const dds::fdds::SampleInfo& info) {
  if (stale_.before_start(info)) return;
  if (!planning::is_planner_name(str(r.algorithm())))
    return spdlog::warn("set-default-planner: '{}' is neither an algorithm nor a preset", str(r.algorithm()));
  std::lock_guard lock(mutex_);
  default_planner_name_ = str(r.algorithm());
  msg::DefaultPlanner d;
  d.algorithm(default_planner_name_);
  d.version(++default_version_);
  default_planner_.write(d);
  spdlog::info("default planner is now {}", default_planner_name_);
  save_default_planner();
}

void Estimator::restore_default_planner() {
  const std::string& file = options_.state_file;
  if (file.empty() || !std::filesystem::exists(file)) return;
  std::string name;
  std::ifstream(file) >> name;
  if (!planning::is_planner_name(name))
    return spdlog::warn("{}: '{}' is neither an algorithm nor a preset; the default planner stays {}", file, name,
                        default_planner_name_);
  default_planner_name_ = name;
  spdlog::info("default planner {} (kept in {})", name, file);
}

void Estimator::save_default_planner() const {
  if (options_.state_file.empty()) return;
  try {  // the new default holds either way; only its surviving a restart is lost
    io::write_file_atomically(options_.state_file, default_planner_name_ + "\n");
  } catch (const std::exception& e) {
    spdlog::warn("the default planner will not survive a restart: {}", e.what());
  }
}

}  // namespace uavplan::estimator
