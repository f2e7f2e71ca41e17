#pragma once
// The heartbeat every service but the planners sends on uavplan/service/status
// (planners send PlannerStatus, which also says what they offer).
#include <string>

#include "service_main.hpp"
#include "topics.hpp"
#include "uavplan.h"
#include "uavplanPubSubTypes.h"

namespace uavplan::dds {

class ServiceHeartbeat {
 public:
  ServiceHeartbeat(Node& node, const std::string& instance, const std::string& service)
      : writer_(node.writer<msg::ServiceStatus, msg::ServiceStatusPubSubType>(topics::kServiceStatus.name,
                                                                              topics::kServiceStatus.qos)) {
    status_.instance(instance);
    status_.service(service);
  }

  /// Writes one heartbeat now, saying `detail` (shown by `uavplan status`).
  void beat(const std::string& detail) {
    status_.detail(detail);
    status_.heartbeat(now_ms());
    writer_.write(status_);
  }

 private:
  msg::ServiceStatus status_;
  Writer<msg::ServiceStatus> writer_;
};

}  // namespace uavplan::dds
