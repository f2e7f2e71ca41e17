find_package(Python3 REQUIRED COMPONENTS Interpreter)
# The fuzz harness: every regression input, then mutated missions for a
# bounded time (fuzz_missions.py). Labelled so it can run alone: ctest -L fuzz.
add_test(NAME fuzz.missions
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_missions.py --uavplan $<TARGET_FILE:uavplan>
                 --examples ${CMAKE_SOURCE_DIR}/examples --seconds 60)
set_tests_properties(fuzz.missions PROPERTIES TIMEOUT 300 LABELS fuzz)
# The other files uavplan reads (issue 18): evaluate's path files and the
# geodata GDAL opens, a corpus of reproducers, then mutations (fuzz_files.py).
add_test(NAME fuzz.files
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_files.py --uavplan $<TARGET_FILE:uavplan>
                 --examples ${CMAKE_SOURCE_DIR}/examples --seconds 45)
set_tests_properties(fuzz.files PROPERTIES TIMEOUT 300 LABELS fuzz)
