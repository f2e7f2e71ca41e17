# Unit tests: GoogleTest under ctest. The data directory holds a copy of the
# spec's conformance vectors so the tests need nothing outside the repository.
add_executable(uavplan_unit_tests
  unit/test_conformance.cpp
  unit/test_bucketed_keys.cpp
  unit/test_cost_terms.cpp
  unit/test_energy.cpp
  unit/test_momentum.cpp
  unit/test_geodesy_terrain.cpp
  unit/test_mission_loader.cpp
  unit/test_file_readers.cpp
  unit/test_mission_doc.cpp
  unit/test_clearance.cpp
  unit/test_centre_grid.cpp
  unit/test_flight_checks.cpp
  unit/test_target_timeline.cpp
  unit/test_flight_repair.cpp
  unit/test_routes.cpp
  unit/test_optimizers.cpp
  unit/test_islands.cpp
  unit/test_planning.cpp
  unit/test_comparison.cpp
  unit/test_plan_checks.cpp
  unit/test_route_polish.cpp
  unit/test_prisms.cpp
  unit/test_mission_legs.cpp
  unit/test_geodata.cpp
  unit/test_vehicle_mission.cpp
  unit/test_gis_outputs.cpp
)
target_link_libraries(uavplan_unit_tests PRIVATE uavplan::core fcl yaml-cpp GDAL::GDAL GTest::gtest_main)  # FCL: cross-checks; GDAL: fixtures
if(UAVPLAN_SANITIZE)
  target_compile_definitions(uavplan_unit_tests PRIVATE UAVPLAN_SANITIZED_BUILD)
endif()
target_compile_definitions(uavplan_unit_tests PRIVATE
  UAVPLAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  UAVPLAN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples"
  UAVPLAN_DOCS="${CMAKE_SOURCE_DIR}/docs")
uavplan_set_warnings(uavplan_unit_tests)
include(GoogleTest)
gtest_discover_tests(uavplan_unit_tests DISCOVERY_TIMEOUT 60)

# The services' adapters, without DDS traffic.
add_executable(uavplan_service_tests services/test_convert.cpp services/test_limits_walk.cpp
  services/test_admission_queue.cpp services/test_world_store.cpp services/test_recent_ids.cpp
  services/test_island_workers.cpp services/test_comparison_report.cpp
  ${CMAKE_SOURCE_DIR}/services/energy_estimator/admission_queue.cpp
  ${CMAKE_SOURCE_DIR}/services/planner/island_workers.cpp)
target_include_directories(uavplan_service_tests PRIVATE ${CMAKE_SOURCE_DIR}/services/energy_estimator
  ${CMAKE_SOURCE_DIR}/services/planner)
target_link_libraries(uavplan_service_tests PRIVATE uavplan_dds yaml-cpp GTest::gtest_main)
target_compile_definitions(uavplan_service_tests PRIVATE UAVPLAN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
uavplan_set_warnings(uavplan_service_tests)
gtest_discover_tests(uavplan_service_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(flights)
add_subdirectory(cli)
add_subdirectory(energy)
add_subdirectory(maps)
add_subdirectory(system)
add_subdirectory(deploy)
add_subdirectory(fuzz)
add_subdirectory(claims)
