# Board linux-aarch64: everything the host build has except the benchmarks (firmware libraries,
# the HAL for Linux, the SIL parts, the tools and every test suite), cross-compiled for aarch64.
# The top-level CMakeLists.txt adds those; this folder only checks the set-up and states how the
# programs run: on this machine through CMAKE_CROSSCOMPILING_EMULATOR (qemu-aarch64-static), on
# the flight computer natively, e.g. windhover-fc --iface can0 (see docs/boards.md).
if(NOT CMAKE_CROSSCOMPILING_EMULATOR)
  message(WARNING "linux-aarch64: no CMAKE_CROSSCOMPILING_EMULATOR: the tests cannot run on this machine")
endif()
message(STATUS "linux-aarch64: tests run through ${CMAKE_CROSSCOMPILING_EMULATOR}")
