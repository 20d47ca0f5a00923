# Closed-loop tests: the whole cascade on the simulated plant (paper scenario, tuned flights,
# the discrete-time limits of docs/equations.md section 7), and the command-line and gain-file errors.
windhover_add_gtest(sim_closed_loop_test
  SOURCES closed_loop_test.cpp
  LIBS windhover_sim
  LABELS closed_loop)
windhover_add_gtest(sim_input_test
  SOURCES sim_input_test.cpp
  LIBS windhover_sim)
# The metrics over [settle_s, end] that windhover-sim and windhover-sil-report share, and what a
# flight without a step in that window reports.
windhover_add_gtest(sim_metrics_test
  SOURCES metrics_test.cpp
  LIBS windhover_sim)
# The same through the programs: windhover-sim, and windhover-sil-report on a pair of node logs.
if(NOT CMAKE_CROSSCOMPILING AND TARGET windhover-sil-report)
  add_test(NAME sim.short_flight_has_no_metrics
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/short_flight_test.sh ${PROJECT_BINARY_DIR})
endif()
# The simulated raw sensors (IMU, barometer, magnetometer, GNSS, motion capture) against the
# motion and the datasheet figures they model.
windhover_add_gtest(sim_raw_sensors_test
  SOURCES raw_sensors_test.cpp
  LIBS windhover_plant windhover_estimation)
# Flights on the on-board estimate: accuracy against truth, tracking, and IMU failures.
windhover_add_gtest(sim_estimated_flight_test
  SOURCES estimated_flight_test.cpp
  LIBS windhover_sim
  LABELS closed_loop estimation)
