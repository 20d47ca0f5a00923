# Tests of the simulated plant (sil/plant) and the SIL configuration (sil/config).
windhover_add_gtest(windhover_plant_test
  SOURCES plant_test.cpp disturbance_test.cpp wind_test.cpp sensor_mismatch_test.cpp
  LIBS windhover_plant
  LABELS plant)
windhover_add_gtest(windhover_sil_config_test
  SOURCES config_test.cpp
  LIBS windhover_sil_config windhover_plant GTest::gmock
  LABELS plant config)

# Replaces the global operator new to count allocations: a binary of its own.
windhover_add_gtest(windhover_plant_no_alloc_test
  SOURCES no_alloc_test.cpp
  LIBS windhover_plant
  LABELS plant)

# The plant node's simulated ESCs (sil/can/esc_emulator.hpp).
windhover_add_gtest(windhover_esc_emulator_test
  SOURCES esc_emulator_test.cpp
  LIBS windhover_plant windhover_dronecan
  LABELS plant sil)

# The plant node's parameter table, its stored form and services (sil/can/plant_params.hpp).
windhover_add_gtest(windhover_plant_params_test
  SOURCES plant_params_test.cpp
  LIBS windhover_plant_params windhover_hal_memory
  LABELS plant sil)
target_compile_definitions(windhover_plant_params_test PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The plant node's logs (sil/can/plant_ulog.hpp): plant_log.csv's columns, and the ULog file
# beside it read back (docs/ulog.md, "The plant's file").
windhover_add_gtest(windhover_plant_ulog_test
  SOURCES plant_ulog_test.cpp
  LIBS windhover_plant_ulog windhover_replay
  LABELS plant sil ulog)
