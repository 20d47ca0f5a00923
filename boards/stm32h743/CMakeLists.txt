# Board stm32h743: the flight image for a Pixhawk-class STM32H743.
#   cmake --preset stm32h743 && cmake --build --preset stm32h743
# Gives build/stm32h743/boards/stm32h743/windhover-stm32h743.{elf,bin,hex,map} and the reports
# .size.txt (flash and RAM against the budgets) and .stack.txt (worst stack depth of the loop).
include(${PROJECT_SOURCE_DIR}/boards/cmake/board_image.cmake)
add_subdirectory(${PROJECT_SOURCE_DIR}/boards/common ${CMAKE_BINARY_DIR}/boards/common)

# Drivers: no chip needed to compile them, so the host build compiles the same files for
# tests/boards/stm32h743 (against register blocks in RAM).
add_library(windhover_stm32h743_drivers STATIC
  drivers/clock_tree.cpp
  drivers/data_ready_line.cpp
  drivers/dshot_output.cpp
  drivers/fdcan_port.cpp
  drivers/flash_param_storage.cpp
  drivers/icm42688.cpp
  drivers/pwm_output.cpp
  drivers/spi_port.cpp)
target_include_directories(windhover_stm32h743_drivers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_stm32h743_drivers PUBLIC windhover_hal_contracts)
windhover_firmware_target(windhover_stm32h743_drivers)

# OBJECT: the vector table is referenced only by the linker script.
add_library(windhover_stm32h743_startup OBJECT startup.cpp drivers/cycle_clock.cpp)
target_include_directories(windhover_stm32h743_startup PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_stm32h743_startup PUBLIC windhover_cortex_m windhover_hal_contracts)
windhover_firmware_target(windhover_stm32h743_startup)

add_executable(windhover-stm32h743 app/main.cpp)
target_link_libraries(windhover-stm32h743 PRIVATE
  windhover_stm32h743_startup windhover_stm32h743_drivers windhover_app windhover_estimation windhover_compiled_settings
  windhover_build_revision windhover_dronecan windhover_control windhover_cortex_m)
windhover_firmware_target(windhover-stm32h743)
# Budgets of the flight code (static data + stack for RAM). They are not the chip's limits (bank 1
# alone is 1 MiB, the DTCM 128 KiB): they keep growth a decision, each raise with its reason.
#   flash 160 KiB: was 128 KiB until the parameters came to the board (the table's descriptor walk
#     over every config list, the stored record's codec, the flash sector-pair driver and the
#     board's parameter service: 122.0 -> 132.7 KiB, after dropping the unused compiled-in sets).
#     The image must stay in bank 1 (stm32h743.ld: bank 2 holds the parameter sectors).
#   RAM 64 KiB: was 32 KiB until the parameters: app::ParamTable holds 192 descriptors of 128 B
#     (a 93-byte name, min/max/default as doubles) built at start-up, and three whole ParamSets:
#     26.9 KiB, plus the flash job's 1 KiB record buffer; 53.8 KiB in all. Half the DTCM.
windhover_board_image(windhover-stm32h743
  LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/stm32h743.ld
  FLASH_REGIONS FLASH:0x08000000:0x100000
  RAM_REGIONS DTCM:0x20000000:0x20000 AXI_SRAM:0x24000000:0x80000 ITCM:0x00000000:0x10000
  FLASH_BUDGET 163840
  RAM_BUDGET 65536
  STACK_ROOTS main "FlightLoop<.*>::step\\(" SysTick_Handler
  EXTRA_STACK "SysTick exception entry with FPU state (26 words + alignment)=108")
