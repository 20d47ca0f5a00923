# Support shared by the Cortex-M boards (not a board itself): core registers, caches, the DWT
# cycle counter, start-up run-time and the image helpers in boards/cmake.
add_library(windhover_cortex_m STATIC
  cortex_m/core.cpp
  cortex_m/runtime.cpp)
target_include_directories(windhover_cortex_m PUBLIC ${PROJECT_SOURCE_DIR})
windhover_firmware_target(windhover_cortex_m)
