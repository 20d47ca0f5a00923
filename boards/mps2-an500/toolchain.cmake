# Toolchain file of the mps2-an500 board (Arm MPS2 with the AN500 FPGA image: a Cortex-M7 with
# FPv5-D16, as emulated by qemu-system-arm -M mps2-an500).
#   cmake --preset mps2-an500    (or -DCMAKE_TOOLCHAIN_FILE=boards/mps2-an500/toolchain.cmake)
set(WINDHOVER_BOARD "mps2-an500" CACHE STRING "Target board (a folder under boards/, or host)")
include(${CMAKE_CURRENT_LIST_DIR}/../cmake/cortex-m7-toolchain.cmake)
