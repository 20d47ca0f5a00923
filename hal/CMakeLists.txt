# HAL contracts (header-only) and their Linux implementation (SocketCAN, POSIX clock).
add_library(windhover_hal_contracts INTERFACE)
target_include_directories(windhover_hal_contracts INTERFACE ${PROJECT_SOURCE_DIR})
add_subdirectory(linux)
