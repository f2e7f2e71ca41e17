# Checks of deploy/: profile rendering, the compose file.
foreach(case render-profile compose-file)
  add_test(NAME deploy.${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.sh ${CMAKE_SOURCE_DIR} ${case})
endforeach()
add_test(NAME deploy.systemd-units
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.sh ${CMAKE_SOURCE_DIR} systemd-units $<TARGET_FILE_DIR:uavplan>)
