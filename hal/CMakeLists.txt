# Linux implementations of the HAL contracts (the contracts themselves, windhover_hal_contracts,
# are defined at the top level: every board needs them). hal/memory holds in-memory ones for tests.
add_subdirectory(linux)

# Clock (clock_nanosleep on absolute deadlines), real-time set-up, telemetry stream, the host's
# DroneCAN unique_id (linux/host_identity.hpp).
add_library(windhover_hal_linux STATIC linux/realtime.cpp linux/host_identity.cpp)
windhover_strict_warnings(windhover_hal_linux)
find_package(Threads REQUIRED)
target_link_libraries(windhover_hal_linux PUBLIC windhover_hal_contracts Threads::Threads)

add_library(windhover_hal_memory INTERFACE)
target_link_libraries(windhover_hal_memory INTERFACE windhover_hal_contracts)

# Parameter storage: a file replaced atomically (hal/linux/file_param_storage.hpp).
add_library(windhover_hal_linux_params STATIC linux/file_param_storage.cpp)
windhover_strict_warnings(windhover_hal_linux_params)
target_link_libraries(windhover_hal_linux_params PUBLIC windhover_hal_contracts)
target_compile_features(windhover_hal_linux_params PUBLIC cxx_std_20)

# ULog files written by a thread of their own behind a ring (hal/linux/ulog_file_sink.hpp).
add_library(windhover_hal_linux_ulog STATIC linux/ulog_file_sink.cpp)
windhover_strict_warnings(windhover_hal_linux_ulog)
target_link_libraries(windhover_hal_linux_ulog PUBLIC windhover_hal_contracts windhover_log Threads::Threads)
target_compile_features(windhover_hal_linux_ulog PUBLIC cxx_std_20)
