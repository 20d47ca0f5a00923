# Toolchain file of the linux-aarch64 board: a Linux flight computer on a 64-bit Arm (e.g. a
# Raspberry Pi CM4 with a CAN HAT on can0), cross-compiled with Debian's g++-aarch64-linux-gnu 12.
#   cmake --preset linux-aarch64 && cmake --build --preset linux-aarch64 && ctest --preset linux-aarch64
# Programs built here run on this x86-64 machine through qemu-aarch64-static (user-mode
# emulation, with the cross toolchain's libraries as the sysroot), so ctest and
# gtest_discover_tests run every unit test of the tree as aarch64 code.
set(WINDHOVER_BOARD "linux-aarch64" CACHE STRING "Target board (a folder under boards/, or host)")

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

find_program(WINDHOVER_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${WINDHOVER_QEMU_AARCH64} -L /usr/aarch64-linux-gnu)

# Libraries and headers from the cross toolchain only; header-only packages (Eigen) from /usr/share.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# Debian has no aarch64 GoogleTest or nlohmann-json on an amd64 machine without multiarch: these
# package configurations build GoogleTest from /usr/src/googletest (package googletest) and expose
# nlohmann-json's header-only sources without putting the host's /usr/include on the include path.
set(GTest_DIR ${CMAKE_CURRENT_LIST_DIR}/cmake/gtest CACHE PATH "GoogleTest for aarch64 (from source)")
set(nlohmann_json_DIR ${CMAKE_CURRENT_LIST_DIR}/cmake/nlohmann_json CACHE PATH "nlohmann-json headers only")

# Benchmarks are figures of the host; the test suites are what this board runs.
set(WINDHOVER_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
