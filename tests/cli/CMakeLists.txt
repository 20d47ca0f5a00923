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
