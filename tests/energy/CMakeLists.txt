# The energy model as users meet it (issue 16): planner-chosen speeds on
# held-out orchards, vehicle files that fly them, an independent check.
foreach(case plan-chooses-speeds evaluate-flies-the-files-speeds migration-names-the-fix)
  add_test(NAME energy.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/energy_test.sh $<TARGET_FILE:uavplan> ${CMAKE_CURRENT_SOURCE_DIR} ${case})
  set_tests_properties(energy.${case} PROPERTIES TIMEOUT 600)
endforeach()
