#pragma once
// Between the core library's types and the IDL's messages.
#include "uavplan.h"
#include "uavplan/cost/cost_breakdown.hpp"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/comparison.hpp"
#include "uavplan/planning/planner.hpp"

namespace uavplan {

/// A bounded IDL string as std::string (fastddsgen makes them fixed_string<N>).
template <std::size_t N>
std::string str(const eprosima::fastrtps::fixed_string<N>& s) {
  return s.to_string();
}

}  // namespace uavplan

namespace uavplan::dds {

msg::WorldData world_to_msg(const mission::Mission& mission);
/// The world part of a mission (area, terrain, obstacles, geodetic frame).
void world_from_msg(const msg::WorldData& world, mission::Mission& into);

msg::PlanRequest request_from_mission(const mission::Mission& mission, const std::string& request_id,
                                      const std::string& client_id, bool energy_ignored);
/// The planner section of a request (what request_from_mission sends).
msg::PlannerConfig planner_to_msg(const mission::PlannerSettings& planner);
/// A reference route's polyline on the wire (PlanAssignment.routes), and back.
msg::SeedRoute route_to_msg(const planning::ReferenceRoute& route);
planning::ReferenceRoute route_from_msg(const msg::SeedRoute& route);
/// `text` cut to at most `max_bytes` (on a UTF-8 boundary, "..." at the end)
/// for a string<N> field, which Fast DDS would cut silently.
std::string bounded(const std::string& text, std::size_t max_bytes);

/// A mission from a request and the world it runs in; `islands` total.
mission::Mission mission_from_request(const msg::PlanRequest& request, const msg::WorldData& world, int islands);

/// A mission of several legs as one request: `plan` (request_from_mission's,
/// naming the world) and the mission's points, order, round trip, sorties.
msg::MissionRequest mission_request_from(const mission::Mission& mission, const msg::PlanRequest& plan);
/// The mission of a MissionRequest in `world` (mission_from_request and the points).
mission::Mission mission_from_mission_request(const msg::MissionRequest& request, const msg::WorldData& world);
msg::Point3 point_to_msg(const Vec3& p);
Vec3 point_from_msg(const msg::Point3& p);

/// vehicle: of the mission file, the energy model's keys included.
msg::VehicleData vehicle_to_msg(const mission::Vehicle& vehicle);
mission::Vehicle vehicle_from_msg(const msg::VehicleData& vehicle);

msg::CostBreakdown breakdown_to_msg(const cost::CostBreakdown& b);
cost::CostBreakdown breakdown_from_msg(const msg::CostBreakdown& b);

/// The result message's path, cost and search figures as a core PlanResult
/// (what `uavplan plan` writes to its files either way).
planning::PlanResult plan_result_from_msg(const msg::PlanResult& r);

/// One side of a comparison report, and back (algorithm, cost, clearance,
/// times, path).
msg::PlannerFigures figures_to_msg(const planning::PlanResult& r);
planning::PlanResult plan_result_from_figures(const msg::PlannerFigures& f);

/// The report's field for planning::kBaselineAlgorithms[baseline] (0 RRT*,
/// 1 informed RRT*, 2 BIT*), in the world or in the trees widened by the
/// margin (`widened`): `baseline`, `baseline_with_margin`, `informed_rrtstar`...
msg::PlannerFigures& baseline_figures(msg::ComparisonReport& report, std::size_t baseline, bool widened);
const msg::PlannerFigures& baseline_figures(const msg::ComparisonReport& report, std::size_t baseline, bool widened);
/// Every OMPL side of `comparison` into `report`'s fields.
void baselines_to_report(const planning::Comparison& comparison, msg::ComparisonReport& report);

const char* to_string(msg::ErrorCode code);
/// True when two worlds are the same to the last bit (then nothing is pushed).
bool same_world(const msg::WorldData& a, const msg::WorldData& b);

}  // namespace uavplan::dds
