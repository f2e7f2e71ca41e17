# System tests: real service processes on loopback, each test on its own
# random domain id (system_harness.py).
add_executable(request_probe request_probe.cpp)
target_link_libraries(request_probe PRIVATE uavplan_dds)
uavplan_set_warnings(request_probe)
add_executable(load_client load_client.cpp)
target_link_libraries(load_client PRIVATE uavplan_dds)
uavplan_set_warnings(load_client)
add_executable(rogue_answerer rogue_answerer.cpp)
target_link_libraries(rogue_answerer PRIVATE uavplan_dds)
uavplan_set_warnings(rogue_answerer)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
# system.<case> for each case of one of the test files (each runs its cases
# through system_harness.py).
function(uavplan_system_cases file)
  foreach(case ${ARGN})
    add_test(NAME system.${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${file} --bin $<TARGET_FILE_DIR:uavplan>
                     --examples ${CMAKE_SOURCE_DIR}/examples --profile ${CMAKE_SOURCE_DIR}/deploy/fastdds/loopback-udp.xml
                     --render-profile ${CMAKE_SOURCE_DIR}/deploy/render-profile
                     --lan-profile ${CMAKE_SOURCE_DIR}/deploy/fastdds/lan.xml
                     --discovery-profile ${CMAKE_SOURCE_DIR}/deploy/fastdds/discovery-server.xml
                     --make-security ${CMAKE_SOURCE_DIR}/deploy/security/make-security ${case})
    set_tests_properties(system.${case} PROPERTIES TIMEOUT 180 LABELS system RUN_SERIAL TRUE)
  endforeach()
endfunction()
uavplan_system_cases(system_test.py same-result-as-in-process large-world multi-host discovery-servers forged-result
                     stray-results
                     concurrent-clients bad-requests cancel swap-planners)
uavplan_system_cases(faults_test.py kill-planner-mid-request frozen-mid-request ctrl-c late-planner-and-no-planners
                     late-estimator world-model-restart-and-no-world kill-world-model-mid-push)
uavplan_system_cases(security_test.py security)
uavplan_system_cases(legs_test.py legs-same-as-in-process legs-planner-killed legs-cancel legs-wait-for-turn
                     legs-forged-result)
uavplan_system_cases(comparator_test.py comparator-end-to-end compare-without-a-report forged-comparison)

# The same kill -9 over loopback.xml (UDP + shared memory), the profile
# docs/deployment.md offers beside the default: docs/results.md, "kill -9 and
# shared memory", saw it fail once in 200+ runs (a write blocked behind the
# dead peer's port); 3 of 3 passed when this test was added. An answer lost
# in a port the kill broke (Fast DDS issue 5469) is run once more: faults_test.py.
add_test(NAME system.kill-planner-mid-request-shm
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.py --bin $<TARGET_FILE_DIR:uavplan>
                 --examples ${CMAKE_SOURCE_DIR}/examples --profile ${CMAKE_SOURCE_DIR}/deploy/fastdds/loopback.xml
                 kill-planner-mid-request)
set_tests_properties(system.kill-planner-mid-request-shm PROPERTIES TIMEOUT 180 LABELS system RUN_SERIAL TRUE)

# Load (issue 27): counts and correctness asserted, times printed (load_test.py).
foreach(case sixteen-clients flood estimator-stall client-stall churn memory mission-flood mission-refused-whole)
  add_test(NAME system.load.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/load_test.py --bin $<TARGET_FILE_DIR:uavplan>
                   --examples ${CMAKE_SOURCE_DIR}/examples --profile ${CMAKE_SOURCE_DIR}/deploy/fastdds/loopback-udp.xml
                   ${case})
  set_tests_properties(system.load.${case} PROPERTIES TIMEOUT 300 LABELS system RUN_SERIAL TRUE)
endforeach()

# Worlds by content and who owns them (worlds_test.py).
foreach(case by-content owned-not-replaced)
  add_test(NAME system.worlds.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/worlds_test.py --bin $<TARGET_FILE_DIR:uavplan>
                   --examples ${CMAKE_SOURCE_DIR}/examples --profile ${CMAKE_SOURCE_DIR}/deploy/fastdds/loopback-udp.xml
                   ${case})
  set_tests_properties(system.worlds.${case} PROPERTIES TIMEOUT 180 LABELS system RUN_SERIAL TRUE)
endforeach()
