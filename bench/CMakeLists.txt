# Google Benchmark suite (not in ctest): `scripts/bench` builds and runs it.
add_executable(uavplan_bench bench_cost.cpp bench_planning.cpp)
target_link_libraries(uavplan_bench PRIVATE uavplan::core benchmark::benchmark_main)
target_compile_definitions(uavplan_bench PRIVATE UAVPLAN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
uavplan_set_warnings(uavplan_bench)

# Through the DDS services (it starts them itself, on a random loopback domain).
add_executable(uavplan_bench_dds bench_dds.cpp bench_security.cpp)
target_link_libraries(uavplan_bench_dds PRIVATE uavplan_dds benchmark::benchmark_main)
target_compile_definitions(uavplan_bench_dds PRIVATE UAVPLAN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
uavplan_set_warnings(uavplan_bench_dds)
