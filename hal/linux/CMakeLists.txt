# Linux implementations of the HAL contracts (namespace windhover::hal::posix).

# SocketCAN: raw CAN sockets on vcan0 / can0 (hal/linux/socketcan_can.hpp).
add_library(windhover_hal_linux_can STATIC socketcan_can.cpp)
windhover_strict_warnings(windhover_hal_linux_can)
target_link_libraries(windhover_hal_linux_can PUBLIC windhover_hal_contracts)
target_compile_features(windhover_hal_linux_can PUBLIC cxx_std_20)
