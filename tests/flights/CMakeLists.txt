# The model of ArduCopter's flight against real SITL flights (issue 26).
add_library(uavplan_flight_corpus STATIC flight_corpus.cpp)
target_link_libraries(uavplan_flight_corpus PUBLIC uavplan::core)
uavplan_set_warnings(uavplan_flight_corpus)

add_executable(uavplan_flight_replay flight_replay.cpp)
target_link_libraries(uavplan_flight_replay PRIVATE uavplan_flight_corpus)
target_compile_definitions(uavplan_flight_replay PRIVATE UAVPLAN_FLIGHT_DATA="${CMAKE_SOURCE_DIR}/tests/data/flights")
uavplan_set_warnings(uavplan_flight_replay)

add_executable(uavplan_flight_tests test_flight_corpus.cpp)
target_link_libraries(uavplan_flight_tests PRIVATE uavplan_flight_corpus GTest::gtest_main)
target_compile_definitions(uavplan_flight_tests PRIVATE UAVPLAN_FLIGHT_DATA="${CMAKE_SOURCE_DIR}/tests/data/flights")
uavplan_set_warnings(uavplan_flight_tests)
gtest_discover_tests(uavplan_flight_tests DISCOVERY_TIMEOUT 60)
