# Flight code: pure libraries that build for every board (host and bare metal).
add_subdirectory(control)
add_subdirectory(protocol)

# The flight loop (header-only templates over a board: firmware/app/flight_loop.hpp).
add_library(windhover_app INTERFACE)
target_link_libraries(windhover_app INTERFACE windhover_control windhover_hal_contracts)
