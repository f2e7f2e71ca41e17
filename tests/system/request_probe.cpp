// Sends one deliberately bad sample to the running services and prints the
// error code it got back: what the CLI would never send (NaN, oversized
// sequences, deadline 0, ...). Used by system_test.py.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "convert.hpp"
#include "planning_client.hpp"
#include "topics.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/world/clearance.hpp"

using namespace uavplan;

namespace {
int run(int argc, char** argv) {
  CLI::App app{"request_probe"};
  uavplan::dds::NodeOptions node;
  node.profile = UAVPLAN_DEFAULT_PROFILE;
  node.name = "request-probe";
  std::string mission_file, which;
  app.add_option("--domain", node.domain);
  app.add_option("--profile", node.profile);
  app.add_option("MISSION", mission_file)->required();
  app.add_option("CASE", which)->required();
  CLI11_PARSE(app, argc, argv);

  const auto m = mission::load_mission_file(mission_file);
  uavplan::dds::PoolClient client(node);
  // Worlds a hostile client could push: each must be refused, nothing served changes.
  if (which == "oversized-world" || which == "nan-world" || which.rfind("world-", 0) == 0) {
    auto world = uavplan::dds::world_to_msg(m);
    if (which == "nan-world") world.x_max_m(NAN);
    if (which == "world-obstacle-height-1e308") world.obstacles()[0].height_m(1e308);
    if (which == "world-obstacle-height-2-63") world.obstacles()[0].height_m(9223372036854775808.0);
    if (which == "world-width-1e308") world.x_max_m(1e308);
    if (which == "world-terrain-1e308") world.terrain().flat_z(-1e308);
    if (which == "world-self-intersecting-polygon") {
      for (auto [x, y] : {std::pair{0.0, 0.0}, {40.0, 30.0}, {40.0, 0.0}, {0.0, 30.0}}) {
        msg::Point2 v;
        v.x(x);
        v.y(y);
        world.polygon().push_back(v);
      }
    }
    for (std::uint32_t i = 0; which == "oversized-world" && i <= msg::MAX_OBSTACLES; ++i) {
      msg::Obstacle o;
      o.id("extra-" + std::to_string(i));
      o.x(1);
      o.y(1);
      o.radius_m(0.1);
      o.height_m(1);
      o.severity(1);
      world.obstacles().push_back(o);
    }
    std::printf("%s\n", uavplan::dds::to_string(client.push_world(world, std::chrono::seconds(5)).code()));
    return 0;
  }
  if (which == "clearance-through-tree" || which == "clearance-clear" || which == "clearance-one-point") {
    // Through the first tree's centre, or the straight line 30 m up (above
    // every tree), or a single point (malformed: a path needs two).
    const auto& tree = m.world.obstacles.at(0);
    Path path{m.start, {tree.center.x(), tree.center.y(), 2.0}, m.goal};
    if (which == "clearance-clear") path = {{m.start.x(), m.start.y(), 29.0}, {m.goal.x(), m.goal.y(), 29.0}};
    if (which == "clearance-one-point") path = {m.start};
    const auto reply = client.clearance(path, m.vehicle.safety_radius_m, std::chrono::seconds(5));
    std::printf("%s %s", uavplan::dds::to_string(reply.code()), reply.collision_free() ? "clear" : "contact");
    // The world model answers with FCL: its clearance must be this
    // process's closed form (to FCL's GJK tolerance, 1e-4 relative).
    if (reply.code() == msg::NONE) {
      const double exact = uavplan::world::ClearanceChecker(m.world, m.vehicle.safety_radius_m).min_clearance_m(path);
      const bool same = std::abs(reply.min_clearance_m() - exact) <= 1e-4 * std::max(1.0, std::abs(exact));
      if (same)
        std::printf(" (clearance as in process)");
      else
        std::printf(" (clearance %.9g, in process %.9g)", reply.min_clearance_m(), exact);
    }
    std::printf("\n");
    return 0;
  }
  // "compare-CASE": CASE, asking for a comparison; prints both answers' codes.
  const bool compare = which.rfind("compare-", 0) == 0;
  if (compare) which = which.substr(8);
  static int counter = 0;
  msg::PlanRequest r = uavplan::dds::request_from_mission(m, client.client_id() + "-probe-" + std::to_string(++counter),
                                                          client.client_id(), false);
  if (which == "nan-start") {
    r.start().x(NAN);
  } else if (which == "start-in-tree") {
    const auto& tree = m.world.obstacles.at(0);
    r.start().x(tree.center.x());
    r.start().y(tree.center.y());
  } else if (which == "goal-outside") {
    r.goal().x(-10);
  } else if (which == "unknown-algorithm") {
    r.planner().algorithm("simplex");
  } else if (which == "bad-option") {
    msg::Param p;
    p.name("omgea1");
    p.value(1);
    r.planner().params().push_back(p);
  } else if (which == "too-many-params") {
    for (int i = 0; i < 40; ++i) {
      msg::Param p;
      p.name("p" + std::to_string(i));
      p.value(1);
      r.planner().params().push_back(p);
    }
  } else if (which == "too-many-waypoints") {
    r.planner().waypoints(1000);
  } else if (which == "deadline-zero") {
    r.deadline_s(0);
  } else if (which == "empty-id") {
    r.request_id("");
  } else if (which == "dt-1e-7") {
    r.vehicle().energy().model(msg::ENERGY_PAPER);
    r.vehicle().energy().dt_s(1e-7);
  } else if (which == "model-7") {  // an enum value no model has
    r.vehicle().energy().model(static_cast<msg::EnergyModelKind>(7));
  } else if (which == "eta-above-1") {  // a hover power below what the rotors need
    r.vehicle().energy().hover_power_w(10);
  } else if (which == "accel-g") {
    r.vehicle().accel_max_mps2(9.81);
  } else if (which == "wind-with-paper") {
    r.vehicle().energy().model(msg::ENERGY_PAPER);
    r.wind().speed_mps(3);
  } else if (which == "speed-range-above-airspeed") {
    r.vehicle().speed_range_given(true);
    r.vehicle().speed_min_mps(1);
    r.vehicle().speed_max_mps(40);
  } else if (which == "speed-1e-300") {
    r.vehicle().cruise_speed_mps(1e-300);
  } else if (which == "deadline-1e10") {
    r.deadline_s(1e10);
  } else if (which == "weight-1e300") {
    r.weights().energy(1e300);
  } else if (which == "band-1e308") {
    r.band_max_m(1e308);
  } else if (which != "valid") {
    std::fprintf(stderr, "unknown case %s\n", which.c_str());
    return 2;
  }
  const std::atomic<bool> never{false};
  // An empty id can never be matched to its answer: the service must just
  // stay up, which the test checks afterwards.
  const auto slack = which == "empty-id" ? std::chrono::seconds(1) : std::chrono::seconds(5);
  r.compare(compare);
  const auto result = client.send(r, {}, never, {}, slack);
  if (!compare) {
    std::printf("%s\n", uavplan::dds::to_string(result.code()));
    return 0;
  }
  const auto report = client.comparison(str(r.request_id()), std::chrono::seconds(15));
  std::printf("%s %s\n", uavplan::dds::to_string(result.code()),
              report ? uavplan::dds::to_string(report->code()) : "no-report");
  return 0;
}
}  // namespace

// exit_process: no DDS goodbye (dds_node.hpp says why).
int main(int argc, char** argv) { uavplan::dds::exit_process(run(argc, argv)); }
