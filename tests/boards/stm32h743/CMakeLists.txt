# Host tests of the STM32H743 drivers: the same driver sources the image is built from, compiled
# for the host and run against register blocks and a message RAM in ordinary memory. DShot
# (drivers/dshot_output.hpp) is a header-only template tested with a recording cache in place of
# the M7's; its .cpp (the cache clean, in asm) is the image's only.
set(drivers ${PROJECT_SOURCE_DIR}/boards/stm32h743/drivers)
add_library(windhover_stm32h743_drivers_host STATIC
  ${drivers}/clock_tree.cpp
  ${drivers}/data_ready_line.cpp
  ${drivers}/fdcan_port.cpp
  ${drivers}/icm42688.cpp
  ${drivers}/pwm_output.cpp
  ${drivers}/spi_port.cpp)
target_include_directories(windhover_stm32h743_drivers_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_stm32h743_drivers_host PUBLIC windhover_hal_contracts)
windhover_firmware_target(windhover_stm32h743_drivers_host)

windhover_add_gtest(board_stm32h743_driver_test
  SOURCES clock_tree_test.cpp fdcan_config_test.cpp fdcan_port_test.cpp pwm_output_test.cpp gpio_test.cpp
    unique_id_test.cpp icm42688_test.cpp spi_port_test.cpp dshot_output_test.cpp
  LIBS windhover_stm32h743_drivers_host windhover_dronecan
  LABELS board)

# The board's state input on its own sensors, end to end on the models (flight_board.hpp).
windhover_add_gtest(board_stm32h743_estimator_test
  SOURCES estimator_board_test.cpp
  LIBS windhover_stm32h743_drivers_host windhover_app windhover_estimation windhover_control windhover_compiled_settings
    windhover_hal_memory windhover_dronecan
  LABELS board)

# Parameters in a flash sector pair (drivers/flash_param_storage.hpp, header-only template) on the
# flash controller model: the storage contract, every power cut of a save and an erase; and the
# board's parameter service on it (board_params.hpp: boot, SAVE/ERASE through the opcode).
windhover_add_gtest(board_stm32h743_flash_test
  SOURCES flash_param_storage_test.cpp board_params_test.cpp
  LIBS windhover_stm32h743_drivers_host windhover_app windhover_estimation windhover_control windhover_compiled_settings
    windhover_dronecan
  LABELS board)
