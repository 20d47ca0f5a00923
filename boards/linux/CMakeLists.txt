# The Linux board: windhover-fc, the flight firmware on a SocketCAN bus (SIL on vcan0 here, a
# flight computer's can0 with boards/linux-aarch64).
add_library(windhover_fc_options fc_options.cpp)
target_include_directories(windhover_fc_options PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_fc_options PUBLIC windhover_compiled_settings windhover_estimation windhover_hal_linux_can windhover_hal_linux
  windhover_dronecan windhover_missions)
windhover_strict_warnings(windhover_fc_options)

add_executable(windhover-fc fc_main.cpp)
target_link_libraries(windhover-fc PRIVATE windhover_fc_options windhover_app windhover_estimation windhover_hal_linux windhover_hal_linux_params windhover_hal_linux_ulog windhover_dronecan
  windhover_build_revision)
windhover_strict_warnings(windhover-fc)
install(TARGETS windhover-fc)
