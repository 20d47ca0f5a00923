# Compile options shared by the project's own targets (never applied to third-party code).

# Strict warnings. Eigen, GoogleTest and nlohmann-json come in as imported targets, whose
# headers CMake passes as -isystem, so these flags judge only our code.
function(windhover_strict_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Werror -Wconversion -Wsign-conversion -Wshadow -Wpedantic
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference)
endfunction()

# Firmware code: single precision everywhere (-Wdouble-promotion catches a stray double),
# no exceptions, no RTTI, and Eigen forbidden from touching the heap (EIGEN_NO_MALLOC turns any
# dynamic allocation inside Eigen into an assertion failure in builds with assertions).
function(windhover_firmware_target target)
  windhover_strict_warnings(${target})
  target_compile_options(${target} PRIVATE
    -Wdouble-promotion -Wfloat-conversion
    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
  target_compile_definitions(${target} PRIVATE EIGEN_NO_MALLOC)
endfunction()
