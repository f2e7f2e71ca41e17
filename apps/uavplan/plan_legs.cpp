// `uavplan plan` for a mission of several legs (planning/mission_legs.hpp):
// planned in this process leg after leg, or through the pool as one mission
// request (legs_via_dds.cpp); written by legs_outputs.cpp.
#include <unistd.h>

#include <cstdio>

#include "commands.hpp"
#include "legs_via_dds.hpp"
#include "plan_parts.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/planning/mission_legs.hpp"

namespace uavplan::cli {

namespace {

// The legs planned in this process, one after another.
planning::MissionPlan plan_legs_here(const PlanArgs& args, const mission::Mission& m) {
  const optim::Termination termination;
  // Progress on a terminal only: a log gets the summary.
  const bool tty = isatty(fileno(stderr)) != 0;
  auto plan = planning::plan_legs(
      m, {args.energy_ignored}, termination, [tty](std::size_t leg, std::size_t legs, int t, double best) {
        if (tty && t % 10 == 0)
          std::fprintf(stderr, "\rleg %zu of %zu  iteration %d  J %.3f   ", leg + 1, legs, t, best);
      });
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  return plan;
}

}  // namespace

int plan_mission_legs(const PlanArgs& args, const mission::Mission& m, RunIdentity& id) {
  if (args.compare) {
    std::fprintf(stderr, "uavplan: --compare takes a mission of one leg\n");
    return kBadInput;
  }
  if (args.via == "dds" && args.requests > 1) {
    std::fprintf(stderr, "uavplan: --requests takes a mission of one leg\n");
    return kBadInput;
  }
  if (m.planner.algorithm.empty() && args.via != "dds") {
    std::fprintf(stderr, "uavplan: --algorithm default needs --via dds (the pool keeps the default)\n");
    return kBadInput;
  }
  planning::MissionPlan plan;
  try {
    if (args.via == "dds") {
      int code = kSystemError;
      auto through_pool = plan_legs_through_pool(args, m, code, id.planned_by);
      if (!through_pool) return code;
      plan = std::move(*through_pool);
    } else {
      plan = plan_legs_here(args, m);
      id.planned_by = "this process, leg after leg";
    }
  } catch (const planning::NoRouteError& e) {  // no sortie can fly: nothing is written
    std::fprintf(stderr, "uavplan: %s\n", io::printable(e.what()).c_str());
    return kNoFeasiblePath;
  }
  return write_legs_outputs(args, m, plan, id);
}

}  // namespace uavplan::cli
