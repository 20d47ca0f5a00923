# SIL over a real vcan0 (label vcan): tools/vcan-run gives each case a bus, natively or inside
# user-mode Linux; under CI=true a case that cannot get one fails instead of skipping.
foreach(case lockstep raw-rate esc-stop realtime)
  add_test(NAME sil.vcan.${case}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sil_bus_test.sh ${PROJECT_BINARY_DIR} ${case})
  set_tests_properties(sil.vcan.${case} PROPERTIES LABELS "sil;vcan" TIMEOUT 900 SKIP_RETURN_CODE 77
    RESOURCE_LOCK windhover_vcan0 RUN_SERIAL TRUE)
endforeach()
