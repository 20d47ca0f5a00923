# Shared part of the bare-metal Cortex-M7 toolchain files (boards/stm32h743, boards/mps2-an500):
# arm-none-eabi-gcc 12 (Debian gcc-arm-none-eabi), Cortex-M7 with the FPv5 double-precision FPU
# (FPv5-D16), hard-float ABI, newlib-nano for memcpy/memset and libm. No heap, no exceptions,
# no RTTI: the compile flags below forbid them for every object of the image (the firmware
# libraries get the same again from windhover_firmware_target()).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy for the image formats")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size for the image report")
set(CMAKE_OBJDUMP arm-none-eabi-objdump CACHE FILEPATH "objdump for the stack report")
# The compiler check links no program (there is no startup code yet at that point).
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(WINDHOVER_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")

# FMA contraction. GCC contracts a*b+c into VFMA.F32 in C++ by default (-ffp-contract=fast); the
# x86-64 host build has no FMA instruction (baseline SSE2) and never does. "off" makes the M7 do
# exactly the host's roundings, so the qemu equivalence test (tests/boards/equivalence) compares
# like with like; "fast" is measured there too (docs/boards.md). Flight images use the same
# setting as the test image, so the test covers the code that flies.
set(WINDHOVER_FP_CONTRACT "off" CACHE STRING "-ffp-contract= for the Cortex-M7 boards (off or fast)")

# -Wno-psabi: GCC notes that passing std::span changed ABI in GCC 7.1; every object of an image is
# built by this one compiler, so the note is noise.
# -fstack-usage and -fcallgraph-info=su write <object>.su and <object>.ci next to each object;
# boards/cmake/stack_report.py reads them for the worst stack depth of the loop.
set(_windhover_common "${WINDHOVER_CPU_FLAGS} -ffunction-sections -fdata-sections -ffp-contract=${WINDHOVER_FP_CONTRACT} -fstack-usage -fcallgraph-info=su")
set(CMAKE_C_FLAGS_INIT "${_windhover_common}")
set(CMAKE_CXX_FLAGS_INIT "${_windhover_common} -Wno-psabi -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-unwind-tables -fno-asynchronous-unwind-tables")
set(CMAKE_ASM_FLAGS_INIT "${WINDHOVER_CPU_FLAGS}")
# -O2: -O3 grows the image by unrolling and vectorising for little gain on an in-order M7; -Os
# does not inline Eigen's fixed-size kernels (measured at -Os: the estimator's 1 ms step 41,708
# instructions on average against 16,594 at -O2, over its budget). Measured with the estimator in
# the stm32h743 image: 150.3 KiB of flash at -O3, 111.5 KiB at -O2 (budget 128 KiB), 93.2 at -Os.
# As cache entries: CMake appends its own "-O3 -DNDEBUG" to a _RELEASE_INIT and the last -O wins
# (the -O2 that stood here as CMAKE_CXX_FLAGS_RELEASE_INIT was in fact -O3).
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Cortex-M7 release flags")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Cortex-M7 release flags")
# Our own startup code (no crt0), newlib-nano, and no system calls library: nothing provides
# _sbrk, so an image that pulls in malloc does not link (boards/common/cortex_m/heap_forbidden.ld).
set(CMAKE_EXE_LINKER_FLAGS_INIT "${WINDHOVER_CPU_FLAGS} -nostartfiles --specs=nano.specs -Wl,--gc-sections -Wl,--no-warn-rwx-segments")

# Only Eigen (header-only, /usr/share/eigen3/cmake) is looked up; never a host library.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE NEVER)

# Nothing of the host part (HAL for Linux, SIL, tests, benchmarks) is built for a bare-metal board.
set(WINDHOVER_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(WINDHOVER_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
set(WINDHOVER_BUILD_SIL OFF CACHE BOOL "" FORCE)
