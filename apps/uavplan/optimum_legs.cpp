// `uavplan optimum` for a mission of several legs (issue 30): the exact
// shortest tour, the reference a multi-leg plan is measured against: every
// leg the exact shortest route around the obstacles (the tangent graph at
// r + r_safe, as for one leg), the order the exact best on those lengths
// (Held-Karp up to kExactOrderMaxPoints points) or the order given.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "output_stage.hpp"
#include "plan_parts.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/planning/mission_legs.hpp"
#include "uavplan/planning/reference_routes.hpp"
#include "uavplan/planning/tour_order.hpp"

namespace uavplan::cli {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct ExactLeg {
  double length_2d_m = kInf;
  bool exact = true;
};

// Every leg a tour may use, exact: from the start and each point to each
// point and the goal.
std::vector<std::vector<ExactLeg>> exact_legs(const mission::Mission& m) {
  const auto nodes = planning::tour_nodes(m);
  const std::size_t count = nodes.size(), goal = count - 1;
  planning::RouteOptions exact;
  exact.count = 1;
  exact.margin_m = 0;
  exact.full_graph_limit = 3000;  // beyond: the corridor method, near-optimal (said)
  std::vector<std::vector<ExactLeg>> legs(count, std::vector<ExactLeg>(count));
  for (std::size_t i = 0; i < goal; ++i)
    for (std::size_t j = 1; j < count; ++j) {
      if (i == j || (i == 0 && j == goal && m.round_trip)) continue;  // home to home: no leg
      const auto routes = planning::reference_routes(planning::leg_mission(m, nodes[i], nodes[j]), exact);
      if (!routes.empty()) legs[i][j] = {routes.front().length_2d_m, routes.front().exact};
    }
  return legs;
}

}  // namespace

int run_optimum_legs(const PlanArgs& args, const mission::Mission& m) {
  const auto began = std::chrono::steady_clock::now();
  const auto legs = exact_legs(m);
  const std::size_t n = m.visits.points.size(), goal = n + 1;
  planning::LegCostMatrix lengths(n + 2, std::vector<double>(n + 2, 0.0));
  for (std::size_t i = 0; i < n + 2; ++i)
    for (std::size_t j = 0; j < n + 2; ++j) lengths[i][j] = i == j ? 0.0 : legs[i][j].length_2d_m;
  const bool best = m.visits.order == mission::VisitOrder::best;
  const planning::TourOrder order = best ? planning::best_order(lengths) : planning::given_order(lengths);
  if (!std::isfinite(order.cost)) {
    std::fprintf(stderr, "uavplan: no tour exists: a point cannot be reached from another around the obstacles\n");
    return kNoFeasiblePath;
  }
  const auto nodes = planning::tour_nodes(m);
  nlohmann::json j;
  j["mission"] = m.name;
  j["optimum_m"] = order.cost;
  j["order"] = nlohmann::json::array();
  j["order_rule"] = mission::to_string(m.visits.order);
  j["order_exact"] = order.exact;
  j["legs"] = nlohmann::json::array();
  bool every_leg_exact = true;
  double climb_bound_m = 0;  // each leg at least sqrt(l^2 + dz^2): a bound in 3-D
  std::size_t at = 0;
  std::vector<std::size_t> tour = order.visits;
  tour.push_back(goal);
  for (const std::size_t v : tour) {
    const ExactLeg& leg = legs[at][v];
    const double dz = nodes[v].z() - nodes[at].z();
    climb_bound_m += std::hypot(leg.length_2d_m, dz);
    every_leg_exact = every_leg_exact && leg.exact;
    j["legs"].push_back({{"from", planning::node_name(m, at)},
                         {"to", planning::node_name(m, v)},
                         {"length_2d_m", leg.length_2d_m},
                         {"exact", leg.exact}});
    if (v != goal) j["order"].push_back(planning::node_name(m, v));
    at = v;
  }
  j["length_3d_at_least_m"] = climb_bound_m;
  j["legs_exact"] = every_leg_exact;
  j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  try {
    OutputStage stage(args.out);
    stage.protect(run_inputs(args, m));
    stage.write("result.json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    stage.commit(owned_outputs());
    g_outputs_committed = true;
  } catch (const std::exception& e) {
    return outputs_not_written(e);
  }
  if (args.json) {
    j["exit_code"] = kSuccess;
    j["outputs_written"] = true;
    std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    g_json_printed = true;
    return kSuccess;
  }
  std::string names = "start";
  for (const std::size_t v : order.visits) names += " -> " + io::printable(planning::node_name(m, v));
  names += m.round_trip ? " -> start" : " -> goal";
  std::printf("optimum     %.6f m: the shortest tour around the obstacles (r + r_safe), %zu legs, %s%s\n", order.cost,
              tour.size(), best ? (order.exact ? "the exact best order" : "a heuristic order") : "the order given",
              every_leg_exact ? "" : " (a leg near-optimal: over 3000 obstacles)");
  if (best && !order.exact)
    std::printf("bound       no order is shorter than %.6f m (the order is %.1f %% above it at most)\n",
                order.lower_bound, 100 * (order.cost / order.lower_bound - 1));
  std::printf("order       %s\n", names.c_str());
  std::printf("3-D         at least %.6f m with each leg's climb (horizontal lengths above: the legs change height)\n",
              climb_bound_m);
  std::printf("wrote       %s/result.json (every leg's exact length; no vehicle file: plan the mission for one)\n",
              io::printable(args.out).c_str());
  return kSuccess;
}

}  // namespace uavplan::cli
