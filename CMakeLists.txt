cmake_minimum_required(VERSION 3.22)
project(uavplan VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the planner's speed targets assume it.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(UAVPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UAVPLAN_BUILD_TESTS "Build the unit tests" ON)
option(UAVPLAN_BUILD_BENCH "Build the Google Benchmark suite" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake /usr/share/cmake/geographiclib)
include(ProjectWarnings)
include(Sanitizers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)  # the tests' cross-check of the clearance
find_package(GDAL CONFIG REQUIRED)  # 3.6 on Debian 12: OGR vectors and rasters in
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(Threads REQUIRED)
find_package(ompl REQUIRED)  # OMPL 1.5: OMPL_INCLUDE_DIRS / OMPL_LIBRARIES only
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS Security's files, checked before Fast DDS sees them
find_program(FASTDDSGEN fastddsgen REQUIRED)

add_subdirectory(core)
add_subdirectory(services)
add_subdirectory(apps/uavplan)

if(UAVPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(UAVPLAN_BUILD_BENCH AND NOT UAVPLAN_SANITIZE)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
