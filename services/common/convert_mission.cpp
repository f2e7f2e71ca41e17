// A mission of several legs on the wire (MissionRequest), and back.
#include "convert.hpp"

namespace uavplan::dds {

msg::MissionRequest mission_request_from(const mission::Mission& m, const msg::PlanRequest& plan) {
  msg::MissionRequest r;
  r.plan(plan);
  for (const auto& v : m.visits.points) {
    msg::VisitData d;
    d.id(v.id);
    d.position(point_to_msg(v.position));
    r.visits().push_back(d);
  }
  r.order(m.visits.order == mission::VisitOrder::best ? msg::ORDER_BEST : msg::ORDER_GIVEN);
  r.round_trip(m.round_trip);
  r.sorties(m.sorties == mission::Sorties::automatic ? msg::SORTIES_AUTO : msg::SORTIES_ONE);
  r.hold_s(m.visits.hold_s);
  return r;
}

mission::Mission mission_from_mission_request(const msg::MissionRequest& r, const msg::WorldData& world) {
  mission::Mission m = mission_from_request(r.plan(), world, static_cast<int>(std::max(1u, r.plan().islands())));
  for (const auto& v : r.visits()) m.visits.points.push_back({str(v.id()), point_from_msg(v.position())});
  m.visits.order = r.order() == msg::ORDER_BEST ? mission::VisitOrder::best : mission::VisitOrder::given;
  m.visits.hold_s = r.hold_s();
  m.round_trip = r.round_trip();
  m.sorties = r.sorties() == msg::SORTIES_AUTO ? mission::Sorties::automatic : mission::Sorties::one;
  return m;
}

}  // namespace uavplan::dds
