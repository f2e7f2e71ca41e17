# docs/claims.md: every promise of the README names the ctest tests that
# check it. check_claims.py fails on a name `ctest -N` does not list here
# (it only lists: no test runs twice) and on a claim with no test (`none`).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs.claims
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_claims.py --ctest ${CMAKE_CTEST_COMMAND}
                 --ctest-dir ${CMAKE_BINARY_DIR} --bench-dir $<TARGET_FILE_DIR:uavplan> --claims ${CMAKE_SOURCE_DIR}/docs/claims.md)
set_tests_properties(docs.claims PROPERTIES TIMEOUT 60 LABELS docs)

# docs/bench-orchard.md is bench's own table (scripts/bench-orchard writes it):
# the figures that do not depend on the machine must be what bench prints.
add_test(NAME docs.bench-orchard
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_doc.py --uavplan $<TARGET_FILE:uavplan>
                 --root ${CMAKE_SOURCE_DIR})
set_tests_properties(docs.bench-orchard PROPERTIES TIMEOUT 300 LABELS docs)
