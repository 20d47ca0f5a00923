# Bad input of every program: bad_input.tsv lists the runs (program, arguments, exit
# status, message, nothing half-written), bad_input.sh runs them. The bad-interface rows need a
# real SocketCAN and run inside tools/vcan-run (label vcan).
# The scripts start the programs directly: on a cross build (linux-aarch64) they would need the
# emulator in every call, and they test the same sources the host build runs them on.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
add_test(NAME cli.bad_input
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.tsv)
set_tests_properties(cli.bad_input PROPERTIES LABELS cli TIMEOUT 600)

add_test(NAME cli.vcan.bad_interfaces
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_vcan.sh ${PROJECT_BINARY_DIR})
set_tests_properties(cli.vcan.bad_interfaces PROPERTIES LABELS "cli;vcan" TIMEOUT 400 SKIP_RETURN_CODE 77
  RESOURCE_LOCK windhover_vcan0 RUN_SERIAL TRUE)

# tools/stage-times makes docs/testing.md's table of stages from a run's stage file: the counts
# and times of every stage in their rows, the sum in the last (stages_full.tsv adds up to 3335 s).
add_test(NAME cli.stage_times
  COMMAND ${PROJECT_SOURCE_DIR}/tools/stage-times --from ${CMAKE_CURRENT_SOURCE_DIR}/data/stages_full.tsv)
set_tests_properties(cli.stage_times PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "\\(854 tests, .*\\| 150 s \\|.*the 20 `vcan` tests .*\\| 610 s \\|.*\\(851 tests\\) \\| 574 s \\|.*: 30 targets x 200,000 inputs \\| 120 s \\|.*\\*\\*55 min 35 s\\*\\*")
