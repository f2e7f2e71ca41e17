# Command-line tests: real runs of the uavplan binary; cli.<case> for each
# case of one of the scripts (each takes UAVPLAN EXAMPLES DATA CASE).
function(uavplan_cli_cases script)
  foreach(case ${ARGN})
    add_test(NAME cli.${case}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:uavplan> ${CMAKE_SOURCE_DIR}/examples
                     ${CMAKE_SOURCE_DIR}/tests/data ${case})
  endforeach()
endfunction()
uavplan_cli_cases(cli_test.sh plan-writes-outputs plan-enu-has-no-waypoints-file plan-terrain-grid plan-infeasible-exits-3
                  bad-input-exits-2-and-keeps-output evaluate-matches-the-spec bench-writes-every-file
                  unflyable-writes-no-vehicle-file gcs-formats-read-back field-data-in cli-surface
                  flown-corner-is-checked acceptance-radius optimum-bounds-a-concave-field terrain-grid-duplicate-keys
                  enu-origin-vehicle-files)
uavplan_cli_cases(launch_test.sh launch-takes-a-preset launch-restarts-a-failed-service
                  launch-writes-no-log-through-a-symlink)
uavplan_cli_cases(compare_test.sh plan-compare-writes-comparison compare-when-rrtstar-finds-no-path)
uavplan_cli_cases(report_test.sh top-view-labels speed-hint-stops-within-the-margin report-renders plot-failure-is-said)
uavplan_cli_cases(hostile_test.sh no-code-from-data hostile-files hostile-geodata)
uavplan_cli_cases(geodetic_test.sh geodetic-across-the-antimeridian geodetic-high-latitude-open-field)

# Field data as GIS tools write it, vehicle files as ArduCopter flies them,
# outputs that stay one set (issue 28).
foreach(case dem-units-and-scales multipart-and-buildings geopackage-and-text-as-written
             evaluate-reads-what-arducopter-flies outputs-stay-one-set numbers-and-streams-as-meant unclear-cases-say-why
             enu-csv-in-metres what-was-read-is-said)
  add_test(NAME cli.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/field_files_test.sh $<TARGET_FILE:uavplan> ${CMAKE_SOURCE_DIR}/examples ${case})
endforeach()

# The README's commands, verbatim, from another working directory.
add_test(NAME cli.readme-first-plan
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.sh ${CMAKE_SOURCE_DIR}/README.md $<TARGET_FILE_DIR:uavplan>
                 ${CMAKE_SOURCE_DIR}/examples local)
add_test(NAME system.readme-dds
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.sh ${CMAKE_SOURCE_DIR}/README.md $<TARGET_FILE_DIR:uavplan>
                 ${CMAKE_SOURCE_DIR}/examples dds)
set_tests_properties(system.readme-dds PROPERTIES TIMEOUT 180 LABELS system RUN_SERIAL TRUE)

# README promises that had no test (docs/claims.md names them).
foreach(case docs-exist outputs-documented unflyable-gets-plots rel-home-heights warn-clearance-kept forest-300-plans
             geodata-in-any-form make-geodata install-deps-idempotent build-layout)
  add_test(NAME claims.${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/claims_test.sh ${CMAKE_SOURCE_DIR}
                                       $<TARGET_FILE_DIR:uavplan> ${case})
endforeach()
add_test(NAME claims.main-job COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/claims_test.sh ${CMAKE_SOURCE_DIR}
                                      $<TARGET_FILE_DIR:uavplan> main-job)
set_tests_properties(claims.main-job PROPERTIES TIMEOUT 300 LABELS system RUN_SERIAL TRUE)

# Missions of several legs (issue 30).
foreach(case orchard-inspection optimum-tour round-trip-and-no-fly no-fly-from-geodata sorties-keep-the-reserve
             outputs-of-sorties force-unsafe-names-the-files auto-keeps-one-flight no-sortie-fits-the-battery)
  add_test(NAME cli.legs-${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/legs_test.sh $<TARGET_FILE:uavplan> ${CMAKE_SOURCE_DIR}/examples ${case})
endforeach()

# What an operator signs off (issue 31): field data, load-time keys, the report's checks.
foreach(case field-columns load-time-keys report-signoff clearance-vocabulary gis-files)
  add_test(NAME cli.signoff-${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signoff_test.sh $<TARGET_FILE:uavplan> ${CMAKE_SOURCE_DIR}/examples ${case})
endforeach()

# A newcomer's field day (polish5): no-fly zones as zones, no "-nan", refused folders left clean, far obstacles said.
foreach(case no-fly-zones-as-zones not-flyable-summary-has-no-nan refused-out-leaves-nothing far-obstacles-are-said
             wind-it-cannot-fly-against)
  add_test(NAME cli.field-${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/field_messages_test.sh $<TARGET_FILE:uavplan> ${case})
endforeach()
