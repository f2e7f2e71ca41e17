# The core library: everything the paper computes, no DDS.
add_library(uavplan_core
  src/geodesy/local_frame.cpp
  src/world/terrain.cpp
  src/world/world.cpp
  src/world/clearance.cpp
  src/world/fcl_clearance.cpp
  src/error.cpp
  src/mission/mission.cpp
  src/mission/mission_loader.cpp
  src/mission/yaml_reader.cpp
  src/mission/area_reader.cpp
  src/mission/world_reader.cpp
  src/mission/vehicle_reader.cpp
  src/mission/planner_reader.cpp
  src/mission/mission_limits.cpp
  src/mission/regular_file.cpp
  src/mission/parameters.cpp
  src/autopilot/leg_profile.cpp
  src/autopilot/waypoint_navigator.cpp
  src/autopilot/target_timeline.cpp
  src/autopilot/arducopter_flight.cpp
  src/autopilot/autopilot_frame.cpp
  src/cost/momentum_power.cpp
  src/cost/flight_profile.cpp
  src/cost/power_table.cpp
  src/cost/paper_energy.cpp
  src/cost/energy_model.cpp
  src/cost/cost_model.cpp
  src/cost/arducopter_model.cpp
  src/cost/arducopter_objective.cpp
  src/cost/flight_checks.cpp
  src/geometry/polygon.cpp
  src/geometry/centre_grid.cpp
  src/optim/particle_swarm.cpp
  src/optim/gepso.cpp
  src/optim/pso.cpp
  src/optim/tlbo.cpp
  src/optim/registry.cpp
  src/optim/run.cpp
  src/optim/compass_search.cpp
  src/island/mailbox_channel.cpp
  src/island/island.cpp
  src/island/archipelago.cpp
  src/planning/path_problem.cpp
  src/planning/planner.cpp
  src/planning/selection.cpp
  src/planning/rrtstar.cpp
  src/planning/reference_routes.cpp
  src/planning/presets.cpp
  src/planning/flight_repair.cpp
  src/planning/waypoint_acceptance.cpp
  src/planning/landing_check.cpp
  src/planning/planning_margin.cpp
  src/planning/speed_choice.cpp
  src/planning/energy_optimum.cpp
  src/planning/comparison.cpp
  src/io/result_json.cpp
  src/io/mission_planner_wpl.cpp
  src/io/gcs_formats.cpp
  src/io/gis_layers.cpp
  src/io/path_file.cpp
  src/io/speed_commands.cpp
  src/io/autopilot_params.cpp
  src/io/printable.cpp
  src/io/number_text.cpp
  src/io/json_reader.cpp
  src/geodata/geodata.cpp
)
add_library(uavplan::core ALIAS uavplan_core)
target_include_directories(uavplan_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(uavplan_core SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(uavplan_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ${GeographicLib_LIBRARIES} Threads::Threads
  PRIVATE GDAL::GDAL fcl yaml-cpp ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system)
target_include_directories(uavplan_core SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
uavplan_set_warnings(uavplan_core)
