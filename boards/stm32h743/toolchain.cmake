# Toolchain file of the stm32h743 board (Pixhawk-class STM32H743, Cortex-M7 at 480 MHz).
#   cmake --preset stm32h743     (or -DCMAKE_TOOLCHAIN_FILE=boards/stm32h743/toolchain.cmake)
set(WINDHOVER_BOARD "stm32h743" CACHE STRING "Target board (a folder under boards/, or host)")
include(${CMAKE_CURRENT_LIST_DIR}/../cmake/cortex-m7-toolchain.cmake)
