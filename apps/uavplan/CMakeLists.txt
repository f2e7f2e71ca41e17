add_executable(uavplan main.cpp plan_command.cpp plan_legs.cpp legs_via_dds.cpp legs_outputs.cpp legs_checks.cpp legs_report.cpp optimum_legs.cpp plan_outputs.cpp plan_via_dds.cpp optimum_command.cpp evaluate_command.cpp world_command.cpp system_commands.cpp
                       launch_command.cpp
                       bench_command.cpp energy_bench_command.cpp gnuplot.cpp plots.cpp plot_top_view.cpp plot_profiles.cpp waypoint_table.cpp
                       output_stage.cpp flight_report.cpp report.cpp report_comparison.cpp run_identity.cpp)
target_link_libraries(uavplan PRIVATE uavplan::core uavplan_dds CLI11::CLI11 OpenSSL::Crypto)
uavplan_set_warnings(uavplan)
target_compile_definitions(uavplan PRIVATE UAVPLAN_VERSION="${PROJECT_VERSION}")
