# Checks of deploy/: profile rendering, the compose file.
foreach(case render-profile compose-file)
  add_test(NAME deploy.${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.sh ${CMAKE_SOURCE_DIR} ${case})
endforeach()
add_test(NAME deploy.systemd-units
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.sh ${CMAKE_SOURCE_DIR} systemd-units $<TARGET_FILE_DIR:uavplan>)
# The docker-compose system test: dockerd, a debootstrapped base image, the
# image build and three runs of the system (ctest -L compose runs it alone).
add_test(NAME deploy.compose COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE_DIR:uavplan>)
set_tests_properties(deploy.compose PROPERTIES TIMEOUT 1500 LABELS "compose;deploy" RUN_SERIAL TRUE)
# The systemd units booted under systemd 252 as PID 1, in a container of the
# same image (compose_test.sh systemd-boot; systemd_in_docker.sh).
add_test(NAME deploy.systemd-boot
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE_DIR:uavplan> systemd-boot)
set_tests_properties(deploy.systemd-boot PROPERTIES TIMEOUT 1500 LABELS "compose;deploy" RUN_SERIAL TRUE)
