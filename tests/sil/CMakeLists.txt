# SIL over a real vcan0 (label vcan): tools/vcan-run gives each case a bus, natively or inside an
# emulated kernel (user-mode Linux, qemu); under CI=true a case that cannot get one fails instead
# of skipping. Label realtime: both nodes on the wall clock, so inside an emulated kernel the
# scheduling is part of the experiment: such a test judges the firmware against the time it was
# given (measured in the run), and like every other test it gets one try.
foreach(case lockstep estimate estimate-outdoor raw-rate esc-stop realtime params plant-params pilot dna fd)
  set(labels "sil;vcan")
  if(NOT case MATCHES "^(lockstep|estimate|estimate-outdoor|params|plant-params|pilot|dna|fd)$")
    list(APPEND labels realtime)
  endif()
  add_test(NAME sil.vcan.${case}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sil_bus_test.sh ${PROJECT_BINARY_DIR} ${case})
  set_tests_properties(sil.vcan.${case} PROPERTIES LABELS "${labels}" TIMEOUT 900 SKIP_RETURN_CODE 77
    RESOURCE_LOCK windhover_vcan0 RUN_SERIAL TRUE)
endforeach()

# The lockstep flight with each guest provider forced (label vcan-forced; tools/run-bus-tests.sh
# runs those of the providers that work here but are not the one auto picks).
foreach(provider uml qemu)
  add_test(NAME sil.vcan-forced.lockstep.${provider}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sil_bus_test.sh ${PROJECT_BINARY_DIR} lockstep)
  set_tests_properties(sil.vcan-forced.lockstep.${provider} PROPERTIES LABELS "sil;vcan-forced" TIMEOUT 900
    ENVIRONMENT "WINDHOVER_VCAN_MODE=${provider}" RESOURCE_LOCK windhover_vcan0 RUN_SERIAL TRUE)
endforeach()
