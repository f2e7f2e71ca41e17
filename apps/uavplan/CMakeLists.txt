add_executable(uavplan main.cpp plan_command.cpp evaluate_command.cpp world_command.cpp system_commands.cpp
                       launch_command.cpp
                       bench_command.cpp energy_bench_command.cpp plots.cpp output_stage.cpp flight_report.cpp report.cpp)
target_link_libraries(uavplan PRIVATE uavplan::core uavplan_dds CLI11::CLI11)
uavplan_set_warnings(uavplan)
target_compile_definitions(uavplan PRIVATE UAVPLAN_VERSION="${PROJECT_VERSION}")
