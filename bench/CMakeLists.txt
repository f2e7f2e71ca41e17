# Google Benchmark suite (not in ctest): `scripts/bench` builds and runs it.
add_executable(uavplan_bench bench_cost.cpp bench_planning.cpp bench_cli.cpp)
target_link_libraries(uavplan_bench PRIVATE uavplan::core benchmark::benchmark_main)
target_compile_definitions(uavplan_bench PRIVATE UAVPLAN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples"
  UAVPLAN_BIN_DIR="$<TARGET_FILE_DIR:uavplan>")
add_dependencies(uavplan_bench uavplan)  # bench_cli.cpp runs the command itself
target_include_directories(uavplan_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)  # mission_fixture.hpp: the corridor
uavplan_set_warnings(uavplan_bench)

# Through the DDS services (it starts them itself, on a random loopback domain).
add_executable(uavplan_bench_dds bench_dds.cpp bench_security.cpp)
target_link_libraries(uavplan_bench_dds PRIVATE uavplan_dds benchmark::benchmark_main)
target_compile_definitions(uavplan_bench_dds PRIVATE UAVPLAN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
uavplan_set_warnings(uavplan_bench_dds)

# Issue 18's study: FCL 0.7's GJK (own and libccd) against the closed-form
# clearance on the unit test's 10^7 segments (docs/results.md).
add_executable(uavplan_fcl_study fcl_gjk_study.cpp)
target_link_libraries(uavplan_fcl_study PRIVATE uavplan::core fcl)
target_include_directories(uavplan_fcl_study PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)  # clearance_segments.hpp
target_compile_definitions(uavplan_fcl_study PRIVATE UAVPLAN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
uavplan_set_warnings(uavplan_fcl_study)

# The pool under load: throughput and latency against clients and planners
# (issue 27). Starts the services and tests/system/load_client processes.
add_executable(uavplan_bench_load bench_load.cpp)
target_link_libraries(uavplan_bench_load PRIVATE nlohmann_json::nlohmann_json benchmark::benchmark_main)
target_compile_definitions(uavplan_bench_load PRIVATE UAVPLAN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples"
  UAVPLAN_DEFAULT_PROFILE="${CMAKE_SOURCE_DIR}/deploy/fastdds/loopback-udp.xml")
add_dependencies(uavplan_bench_load load_client uavplan uavplan-world-model uavplan-energy-estimator uavplan-planner)
uavplan_set_warnings(uavplan_bench_load)
