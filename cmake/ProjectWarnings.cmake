# Warnings are errors on the project's own code only; third-party headers are
# included as SYSTEM so their warnings do not count.
function(uavplan_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Werror)
endfunction()
