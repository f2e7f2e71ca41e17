# The DDS services: thin shells over uavplan::core. Types come from
# idl/uavplan.idl through fastddsgen at build time.
set(UAVPLAN_IDL ${CMAKE_SOURCE_DIR}/idl/uavplan.idl)
set(GEN_DIR ${CMAKE_BINARY_DIR}/generated)
set(GEN_SOURCES ${GEN_DIR}/uavplan.cxx ${GEN_DIR}/uavplanPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${GEN_SOURCES} ${GEN_DIR}/uavplan.h ${GEN_DIR}/uavplanPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${GEN_DIR} ${UAVPLAN_IDL}
  DEPENDS ${UAVPLAN_IDL}
  COMMENT "fastddsgen idl/uavplan.idl"
  VERBATIM)

# Generated code is not ours: compiled without our warning flags.
add_library(uavplan_msgs STATIC ${GEN_SOURCES})
target_include_directories(uavplan_msgs SYSTEM PUBLIC ${GEN_DIR})
target_link_libraries(uavplan_msgs PUBLIC fastrtps fastcdr)
set_target_properties(uavplan_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(uavplan_dds STATIC
  common/dds_node.cpp
  common/convert.cpp
  common/convert_mission.cpp
  common/mission_client.cpp
  common/validation.cpp
  common/landed_comparison.cpp
  common/world_store.cpp
  common/service_main.cpp
  common/planning_client.cpp
  common/security_check.cpp)
target_include_directories(uavplan_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(uavplan_dds PUBLIC uavplan::core uavplan_msgs CLI11::CLI11 spdlog::spdlog OpenSSL::Crypto)
target_compile_definitions(uavplan_dds PUBLIC
  UAVPLAN_DEFAULT_PROFILE="${CMAKE_SOURCE_DIR}/deploy/fastdds/loopback-udp.xml")
uavplan_set_warnings(uavplan_dds)

add_executable(uavplan-world-model world_model/main.cpp world_model/world_model.cpp)
target_link_libraries(uavplan-world-model PRIVATE uavplan_dds)
uavplan_set_warnings(uavplan-world-model)

add_executable(uavplan-planner planner/main.cpp planner/pool_member.cpp planner/island_workers.cpp
               planner/dds_migration_channel.cpp)
target_link_libraries(uavplan-planner PRIVATE uavplan_dds)
uavplan_set_warnings(uavplan-planner)

add_executable(uavplan-energy-estimator energy_estimator/main.cpp energy_estimator/estimator.cpp
  energy_estimator/admission.cpp energy_estimator/admission_queue.cpp energy_estimator/rounds.cpp
  energy_estimator/missions.cpp)
target_link_libraries(uavplan-energy-estimator PRIVATE uavplan_dds)
uavplan_set_warnings(uavplan-energy-estimator)

add_executable(uavplan-comparator comparator/main.cpp comparator/comparator.cpp)
target_link_libraries(uavplan-comparator PRIVATE uavplan_dds)
uavplan_set_warnings(uavplan-comparator)

add_executable(uavplan-discovery-server discovery_server/main.cpp)
target_link_libraries(uavplan-discovery-server PRIVATE uavplan_dds)
uavplan_set_warnings(uavplan-discovery-server)
