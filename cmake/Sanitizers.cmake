# ASan + UBSan for the whole build when UAVPLAN_SANITIZE=ON (CI runs the unit
# tests this way). UBSan is made fatal so that a finding fails the test.
if(UAVPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
