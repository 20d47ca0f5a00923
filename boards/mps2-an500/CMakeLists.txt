# Board mps2-an500: the Cortex-M7 the flight code runs on, emulated by qemu-system-arm.
#   cmake --preset mps2-an500 && cmake --build --preset mps2-an500 && ctest --preset mps2-an500
# The tests replay stimuli recorded by the host build (build the host-release preset first):
# WINDHOVER_STIMULUS_FILE (controller) and WINDHOVER_ESTIMATOR_STIMULUS_FILE (estimator) say where.
include(${PROJECT_SOURCE_DIR}/boards/cmake/board_image.cmake)
add_subdirectory(${PROJECT_SOURCE_DIR}/boards/common ${CMAKE_BINARY_DIR}/boards/common)

# OBJECT: the vector table is referenced by nothing but the linker script, so its object must
# be linked as such (from an archive it would be left out).
add_library(windhover_board_mps2 OBJECT
  startup.cpp
  semihosting.cpp
  console.cpp)
target_include_directories(windhover_board_mps2 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_board_mps2 PUBLIC windhover_cortex_m)
windhover_firmware_target(windhover_board_mps2)

set(WINDHOVER_STIMULUS_FILE "${PROJECT_SOURCE_DIR}/build/host-release/tests/boards/equivalence/stimulus.bin"
    CACHE FILEPATH "Stimulus recorded by the host build (target windhover_stimulus of the host-release preset)")
set(WINDHOVER_ESTIMATOR_STIMULUS_FILE
    "${PROJECT_SOURCE_DIR}/build/host-release/tests/boards/equivalence/estimator_stimulus.bin"
    CACHE FILEPATH "Estimator stimulus recorded by the host build (target windhover_estimator_stimulus of host-release)")
find_program(WINDHOVER_QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)

set(WINDHOVER_MPS2_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/boards/qemu ${CMAKE_BINARY_DIR}/tests/boards/qemu)
