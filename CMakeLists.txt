cmake_minimum_required(VERSION 3.25)
project(windhover VERSION 0.1.0 LANGUAGES C CXX)

# Windhover: adaptive sliding-mode quadrotor flight controller with a disturbance observer.
# Layout: firmware/ (pure flight code), hal/ (contracts and their Linux implementation),
# sil/ (plant, scenarios, runners; host only), boards/ (targets), tests/, tools/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(WindhoverOptions)

# The board decides what is built: "host" builds everything that runs on this machine
# (firmware libraries, HAL for Linux, SIL, tests, benchmarks); bare-metal boards build the
# firmware image only.
set(WINDHOVER_BOARD "host" CACHE STRING "Target board (a folder under boards/, or host)")
option(WINDHOVER_BUILD_TESTS "Build the GoogleTest suites" ON)
option(WINDHOVER_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(WINDHOVER_BUILD_SIL "Build the plant, the simulators and the SIL nodes (host only)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The HAL contracts (hal/*.hpp: C++20 concepts and plain data) are header-only and needed by
# every board, bare metal included; their Linux implementation is in hal/linux.
add_library(windhover_hal_contracts INTERFACE)
target_include_directories(windhover_hal_contracts INTERFACE ${PROJECT_SOURCE_DIR})

add_subdirectory(firmware)
# The scripted test missions (header-only, host code): every board's tree defines the target, so
# that the host programs, the tests and the Cortex-M7 equivalence replay can link it; no flight
# image does (docs/pilot.md, "Modes and the setpoint contract").
add_subdirectory(sil/missions)

if(WINDHOVER_BOARD STREQUAL "host" OR WINDHOVER_BOARD STREQUAL "linux-aarch64")
  add_subdirectory(hal)
  add_subdirectory(boards/linux)
  if(WINDHOVER_BUILD_SIL)
    add_subdirectory(sil)
    add_subdirectory(tools)
  endif()
  if(WINDHOVER_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    include(GoogleTest)
    add_subdirectory(tests)
  endif()
  if(WINDHOVER_BUILD_BENCHMARKS AND WINDHOVER_BOARD STREQUAL "host")
    find_package(benchmark REQUIRED)
    add_subdirectory(tests/benchmarks)
  endif()
endif()

if(NOT WINDHOVER_BOARD STREQUAL "host")
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/boards/${WINDHOVER_BOARD}/CMakeLists.txt)
    message(FATAL_ERROR "WINDHOVER_BOARD=${WINDHOVER_BOARD}: no such board (a folder under boards/, or host)")
  endif()
  # Boards register their own tests (e.g. the qemu equivalence run of mps2-an500); ctest reads
  # them from the top of the build tree, so testing is enabled here.
  enable_testing()
  add_subdirectory(boards/${WINDHOVER_BOARD})
endif()
