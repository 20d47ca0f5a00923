# The stimulus of the cross-target equivalence test (needs the SIL part: plant, closed loop).
# windhover_stimulus records tests/boards/equivalence/stimulus.bin in the build tree; the
# mps2-an500 build replays it in qemu (its WINDHOVER_STIMULUS_FILE points here).
# The estimator's stimulus (estimator_stimulus.hpp): a synthetic flight through the host's Eskf,
# 20 s of 1 kHz IMU, 50 Hz baro and mag, 10 Hz GNSS 110 ms late, with the host's estimate after
# every step. windhover_estimator_stimulus records estimator_stimulus.bin; the mps2-an500 build
# replays it in qemu (WINDHOVER_ESTIMATOR_STIMULUS_FILE), board_estimator_host_test on the host.
add_executable(windhover-record-estimator-stimulus record_estimator_stimulus.cpp)
target_link_libraries(windhover-record-estimator-stimulus PRIVATE windhover_estimation)
target_include_directories(windhover-record-estimator-stimulus PRIVATE ${PROJECT_SOURCE_DIR})
windhover_strict_warnings(windhover-record-estimator-stimulus)
target_compile_options(windhover-record-estimator-stimulus PRIVATE -Wno-double-promotion)
set(WINDHOVER_ESTIMATOR_STIMULUS_ARGS --duration 20 --seed 7)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/estimator_stimulus.bin
  COMMAND windhover-record-estimator-stimulus --out ${CMAKE_CURRENT_BINARY_DIR}/estimator_stimulus.bin
          ${WINDHOVER_ESTIMATOR_STIMULUS_ARGS}
  DEPENDS windhover-record-estimator-stimulus
  COMMENT "Recording the estimator stimulus (host Eskf on a synthetic flight)")
add_custom_target(windhover_estimator_stimulus ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/estimator_stimulus.bin)

windhover_add_gtest(board_estimator_host_test
  SOURCES estimator_replay_test.cpp
  LIBS windhover_estimation
  LABELS board)
add_dependencies(board_estimator_host_test windhover_estimator_stimulus)
target_compile_definitions(board_estimator_host_test PRIVATE
  WINDHOVER_ESTIMATOR_STIMULUS_FILE="${CMAKE_CURRENT_BINARY_DIR}/estimator_stimulus.bin")

if(NOT TARGET windhover_sim)
  return()
endif()

add_executable(windhover-record-stimulus record_stimulus.cpp)
target_link_libraries(windhover-record-stimulus PRIVATE windhover_sim windhover_app windhover_missions windhover_hal_memory)
windhover_strict_warnings(windhover-record-stimulus)

# 6 s of the figure8 scenario on the Iris at 1 kHz: wind gusts and turbulence, 20% mass and
# inertia mismatch, ESC telemetry (measured rotor speeds) on, and the take-off transient.
set(WINDHOVER_STIMULUS_ARGS --scenario figure8 --airframe iris --duration 6 --rate 1000)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/stimulus.bin
  COMMAND windhover-record-stimulus --out ${CMAKE_CURRENT_BINARY_DIR}/stimulus.bin ${WINDHOVER_STIMULUS_ARGS}
  DEPENDS windhover-record-stimulus
  COMMENT "Recording the equivalence stimulus (host closed loop)")
add_custom_target(windhover_stimulus ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/stimulus.bin)

windhover_add_gtest(board_equivalence_host_test
  SOURCES replay_test.cpp
  LIBS windhover_control windhover_app windhover_missions windhover_hal_memory
  LABELS board)
target_compile_options(board_equivalence_host_test PRIVATE -Wno-double-promotion)
add_dependencies(board_equivalence_host_test windhover_stimulus)
target_compile_definitions(board_equivalence_host_test PRIVATE
  WINDHOVER_STIMULUS_FILE="${CMAKE_CURRENT_BINARY_DIR}/stimulus.bin")
