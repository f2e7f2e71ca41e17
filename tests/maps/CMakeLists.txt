# Flyable on maps nobody tuned for (issue 15): every class of fresh_maps.py,
# made from a map seed the sweeps in docs/results.md did not use, planned
# with and without --energy-ignored as a user would (geodetic, vehicle files
# on), judged by uavplan and by independent_check.py; any plan that is not
# flyable, or a verdict the two disagree on, fails.
add_test(NAME maps.fresh-classes-flyable
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/quality-sweep --fresh --seeds 2 --map-seed 3 --fail-unflyable
                 --uavplan $<TARGET_FILE:uavplan>)
set_tests_properties(maps.fresh-classes-flyable PROPERTIES TIMEOUT 900)  # 11 classes, the corridor ~40 s
