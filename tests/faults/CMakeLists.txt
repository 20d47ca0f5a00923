# Faults.
#   fault_model_test      the fault bridge's model, no bus: rates, seeds, order, corruption kinds
#   faults.sim_signals    windhover-sim stopped by SIGINT / SIGTERM writes whole files
#   faults.vcan.CASE      fault-injection SIL flights on real vcan interfaces inside tools/vcan-run
#                         (faults_test.sh; label vcan, one tools/vcan-run per case)
if(TARGET windhover_fault_model)
  windhover_add_gtest(fault_model_test
    SOURCES fault_model_test.cpp
    LIBS windhover_fault_model windhover_dronecan
    LABELS faults)
endif()

# The script tests start the programs directly; not on a cross build (see tests/cli).
if(CMAKE_CROSSCOMPILING)
  return()
endif()
add_test(NAME faults.sim_signals COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_signals_test.sh $<TARGET_FILE:windhover-sim>)
set_tests_properties(faults.sim_signals PROPERTIES LABELS faults TIMEOUT 120)

# Label realtime: the cases with real-time flights (tests/sil/CMakeLists.txt says what it means);
# loss, corrupt and signals fly lockstep only.
foreach(case loss corrupt silence spoof babble restart signals)
  set(labels "faults;vcan")
  if(case MATCHES "^(silence|spoof|babble|restart)$")
    list(APPEND labels realtime)
  endif()
  add_test(NAME faults.vcan.${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.sh ${PROJECT_BINARY_DIR} ${case})
  set_tests_properties(faults.vcan.${case} PROPERTIES LABELS "${labels}" TIMEOUT 900 SKIP_RETURN_CODE 77
    RESOURCE_LOCK windhover_vcan0 RUN_SERIAL TRUE)
endforeach()
