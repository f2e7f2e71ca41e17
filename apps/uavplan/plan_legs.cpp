// `uavplan plan` for a mission of several legs (planning/mission_legs.hpp):
// the legs planned in this process, one vehicle file per sortie, written
// only when every sortie is flyable as ArduCopter flies its file.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "commands.hpp"
#include "legs_via_dds.hpp"
#include "output_stage.hpp"
#include "plan_parts.hpp"
#include "uavplan/io/autopilot_params.hpp"
#include "uavplan/io/gcs_formats.hpp"
#include "uavplan/io/mission_planner_wpl.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/io/result_json.hpp"
#include "uavplan/planning/mission_legs.hpp"

namespace uavplan::cli {

namespace {

std::string sortie_file(std::size_t k, std::size_t sorties, const char* ext) {
  return sorties == 1 ? std::string("mission.") + ext : "mission-" + std::to_string(k + 1) + "." + ext;
}

nlohmann::json plan_to_json(const mission::Mission& m, const planning::MissionPlan& plan) {
  nlohmann::json j;
  j["mission"] = m.name;
  j["flyable"] = plan.flyable;
  j["J_total"] = plan.J_total;
  j["length_m"] = plan.length_m;
  j["energy_J"] = plan.energy_J;
  j["flight_time_s"] = plan.flight_time_s;
  j["evaluations"] = plan.evaluations;
  j["wall_time_s"] = plan.wall_time_s;
  j["order"] = nlohmann::json::array();
  for (const std::size_t v : plan.order.visits) j["order"].push_back(planning::node_name(m, v));
  j["order_rule"] = mission::to_string(m.visits.order);
  j["order_exact"] = plan.order.exact;
  j["order_estimated_J"] = plan.order.cost;
  j["order_lower_bound_J"] = plan.order.lower_bound;
  j["round_trip"] = m.round_trip;
  j["legs"] = nlohmann::json::array();
  const auto nodes = planning::tour_nodes(m);
  for (std::size_t s = 0; s < plan.sorties.size(); ++s)
    for (const std::size_t i : plan.sorties[s].legs) {
      const auto& leg = plan.legs[i];
      nlohmann::json l = io::plan_result_to_json(planning::leg_mission(m, nodes[leg.from], nodes[leg.to]), leg.result);
      l["from"] = planning::node_name(m, leg.from);
      l["to"] = planning::node_name(m, leg.to);
      l["sortie"] = s + 1;
      j["legs"].push_back(std::move(l));
    }
  j["sorties"] = nlohmann::json::array();
  for (std::size_t s = 0; s < plan.sorties.size(); ++s) {
    const auto& sortie = plan.sorties[s];
    nlohmann::json o = io::breakdown_to_json(sortie.flight);
    o["file"] = sortie_file(s, plan.sorties.size(), "waypoints");
    o["returns_to_start"] = sortie.returns_to_start;
    o["visit_miss_m"] = sortie.visit_miss_m;
    o["battery_left_J"] = m.vehicle.energy.e_max_j - sortie.flight.energy_J;
    j["sorties"].push_back(std::move(o));
  }
  return j;
}

void print_plan(const mission::Mission& m, const planning::MissionPlan& plan, const std::string& out,
                bool files_written) {
  std::printf("mission     %s: %zu points, order %s%s%s, %zu sortie(s)\n", io::printable(m.name).c_str(),
              m.visits.points.size(), mission::to_string(m.visits.order), plan.order.exact ? " (exact)" : "",
              m.round_trip ? ", round trip" : "", plan.sorties.size());
  if (!plan.order.exact && m.visits.order == mission::VisitOrder::best && plan.order.lower_bound > 0)
    std::printf("order       heuristic: at most %.1f %% above the best order's estimated J\n",
                100 * (plan.order.cost / plan.order.lower_bound - 1));
  const auto nodes = planning::tour_nodes(m);
  for (std::size_t s = 0; s < plan.sorties.size(); ++s) {
    const auto& sortie = plan.sorties[s];
    for (const std::size_t i : sortie.legs) {
      const auto& leg = plan.legs[i];
      const auto& c = leg.result.cost;
      std::printf("leg %-3zu     %s -> %s: %.2f m, %.1f s, %.0f J, J %.3f, %s\n", i + 1,
                  io::printable(planning::node_name(m, leg.from)).c_str(),
                  io::printable(planning::node_name(m, leg.to)).c_str(), c.length_m, c.flight_time_s, c.energy_J,
                  c.J_total, c.flyable ? "flyable" : "NOT flyable");
    }
    const auto& f = sortie.flight;
    std::printf("sortie %-3zu  %.2f m, %.1f s, %.0f J (%.1f %% of the battery), %s%s\n", s + 1, f.length_m,
                f.flight_time_s, f.energy_J, f.battery_percent,
                f.flyable ? "flyable as ArduCopter flies the file" : "NOT flyable as flown",
                f.within_battery ? "" : " (over the battery's reserve)");
  }
  std::printf("result      %s: J_total %.4f, %.2f m, %.1f s, %.0f J, %zu evaluations in %.2f s\n",
              plan.flyable ? "flyable" : "NOT flyable", plan.J_total, plan.length_m, plan.flight_time_s, plan.energy_J,
              plan.evaluations, plan.wall_time_s);
  std::printf("wrote       %s/result.json%s\n", io::printable(out).c_str(),
              files_written ? (plan.sorties.size() == 1 ? ", mission.waypoints, mission.plan, mission.param"
                                                        : ", mission-N.waypoints and .plan per sortie, mission.param")
              : m.geo       ? " (no vehicle file: not flyable)"
                            : " (no vehicle file: an ENU mission without area.origin)");
}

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

// The legs planned through the pool (legs_via_dds.hpp); nullopt with the
// exit code when one got no plan.
std::optional<planning::MissionPlan> plan_legs_through_pool(const PlanArgs& args, const mission::Mission& m,
                                                            int& code) {
  dds::PoolClient client(args.node);
  std::signal(SIGINT, on_interrupt);  // Ctrl-C cancels the legs in flight rather than killing the client
  std::thread canceller;
  if (args.cancel_after_ms > 0)
    canceller = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(args.cancel_after_ms));
      g_cancel.store(true);
    });
  LegFanout fanout;
  fanout.in_flight = legs_in_flight(client, m.planner.islands);
  std::optional<planning::MissionPlan> plan;
  try {
    plan = planning::plan_legs(m, {args.energy_ignored}, legs_via_dds(client, args, fanout));
  } catch (const LegFailure& e) {
    std::fprintf(stderr, "uavplan: %s\n", e.what());
    code = e.exit_code;
  }
  if (canceller.joinable()) canceller.join();
  if (!plan) return std::nullopt;
  std::string members;
  for (const auto& name : fanout.members) members += (members.empty() ? "" : ", ") + io::printable(name);
  if (!args.json)
    std::printf("served by   the planner pool over DDS (domain %d): legs from %s, %zu at once%s\n", args.node.domain,
                members.c_str(), fanout.in_flight,
                fanout.sent_again > 0 ? (", " + std::to_string(fanout.sent_again) + " sent again").c_str() : "");
  return plan;
}

}  // namespace

int plan_mission_legs(const PlanArgs& args, const mission::Mission& m) {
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
  if (args.via == "dds") {
    int code = kSystemError;
    auto through_pool = plan_legs_through_pool(args, m, code);
    if (!through_pool) return code;
    plan = std::move(*through_pool);
  } else {
    plan = plan_legs_here(args, m);
  }
  const bool vehicle_files = plan.flyable && m.geo.has_value();
  try {
    OutputStage stage(args.out);
    stage.protect(run_inputs(args, m));
    stage.write("result.json",
                plan_to_json(m, plan).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    if (vehicle_files) {
      const std::size_t count = plan.sorties.size();
      for (std::size_t s = 0; s < count; ++s) {
        const auto& sortie = plan.sorties[s];
        const mission::Mission flight = planning::leg_mission(m, sortie.path.front(), sortie.path.back());
        const io::WaypointFileOptions options{sortie.holds_s};
        stage.write(sortie_file(s, count, "waypoints"), io::to_qgc_wpl(flight, sortie.path, sortie.speeds, options));
        stage.write(sortie_file(s, count, "plan"),
                    io::to_qgc_plan(flight, sortie.path, sortie.speeds, sortie.flight.leg_time_s, options));
      }
      if (m.vehicle.autopilot == mission::Autopilot::arducopter)
        stage.write("mission.param", io::to_mission_planner_params(m));
    }
    stage.commit(owned_outputs());
    g_outputs_committed = true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uavplan: %s\n", io::printable(e.what()).c_str());
    return kBadInput;
  }
  print_plan(m, plan, args.out, vehicle_files);
  if (!plan.flyable) {
    for (std::size_t i = 0; i < plan.legs.size(); ++i)
      if (!plan.legs[i].result.cost.flyable)
        std::fprintf(stderr, "uavplan: not flyable: leg %zu (%s -> %s)\n", i + 1,
                     io::printable(planning::node_name(m, plan.legs[i].from)).c_str(),
                     io::printable(planning::node_name(m, plan.legs[i].to)).c_str());
    for (std::size_t s = 0; s < plan.sorties.size(); ++s) {
      const auto& sortie = plan.sorties[s];
      if (!sortie.flight.within_battery)
        std::fprintf(stderr, "uavplan: not flyable: sortie %zu needs %.0f J, over the battery's reserve%s\n", s + 1,
                     sortie.flight.energy_J,
                     m.sorties == mission::Sorties::automatic ? "" : " (sorties: auto splits it)");
      for (const double miss : sortie.visit_miss_m)
        if (miss > 0.5)
          std::fprintf(stderr, "uavplan: not flyable: sortie %zu passes a visit point %.2f m off\n", s + 1, miss);
    }
    std::fprintf(stderr, "uavplan: no vehicle file written\n");
    return kNoFeasiblePath;
  }
  return kSuccess;
}

}  // namespace uavplan::cli
