# HAL tests.
#
# Every test here has the label "hal"; those on a CAN bus also "vcan" (ctest -LE vcan skips them).
# The bus tests: ctest runs them through tools/vcan-run, which gives them a
# vcan0: natively when this machine has one, else inside user-mode Linux or a qemu guest (a
# private vcan0 per run, 3 to 7 s of boot and halt each; tools/vcan/README.md). Run only these
# with: ctest -L '^vcan$' (or tools/run-bus-tests.sh).

windhover_add_gtest(windhover_hal_socketcan_status_test
  SOURCES socketcan_status_test.cpp
  LIBS windhover_hal_linux_can
  LABELS hal)

# A Linux node's GetNodeInfo unique_id: --unique-id, machine-id files, the host-name fallback.
windhover_add_gtest(windhover_hal_host_identity_test
  SOURCES host_identity_test.cpp
  LIBS windhover_hal_linux
  LABELS hal)

# The bus tests are not discovered by gtest_discover_tests (that would run them here, without a
# bus): one ctest runs the whole suite through tools/vcan-run, so it costs one boot of a guest.
# One case alone: tools/vcan-run --module sch_plug -- \
#   build/tests/hal/windhover_hal_socketcan_bus_test --gtest_filter=SocketCanBus.NAME
add_executable(windhover_hal_socketcan_bus_test socketcan_bus_test.cpp)
windhover_strict_warnings(windhover_hal_socketcan_bus_test)
target_link_libraries(windhover_hal_socketcan_bus_test PRIVATE
  windhover_hal_linux_can GTest::gtest GTest::gtest_main)

# --module sch_plug: the flood test plugs the interface's queue with tc.
# --fallback-native: with no way to get a bus, the test still runs here and reports that itself
# (skipped with the fix commands, or failed under CI=true).
add_test(NAME hal.vcan.socketcan_bus
  COMMAND ${PROJECT_SOURCE_DIR}/tools/vcan-run --timeout 240 --module sch_plug --fallback-native
          -- $<TARGET_FILE:windhover_hal_socketcan_bus_test> --gtest_filter=SocketCanBus.*)
# RESOURCE_LOCK: natively, every user of this machine's vcan0 shares it (and the flood test
# plugs it), so such tests must not overlap. SKIP_REGULAR_EXPRESSION matches what the fixture
# prints when it skips for want of a bus, which then skips every case (never under CI=true).
set_tests_properties(hal.vcan.socketcan_bus PROPERTIES
  LABELS "hal;vcan" TIMEOUT 300 RESOURCE_LOCK windhover_vcan0
  SKIP_REGULAR_EXPRESSION "no CAN bus, skipped: cannot open CAN interface")

# tools/vcan-run itself with the provider auto picks here: exit status, output, environment,
# timeout, candump; the errors of providers that cannot run. And with each guest provider forced
# (label vcan-forced; tools/run-bus-tests.sh runs those that work here but are not auto's pick).
add_test(NAME hal.vcan.vcan_run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_run_test.sh ${PROJECT_SOURCE_DIR}/tools/vcan-run)
set_tests_properties(hal.vcan.vcan_run PROPERTIES
  LABELS "hal;vcan" TIMEOUT 300 SKIP_RETURN_CODE 77)
foreach(provider uml qemu)
  add_test(NAME hal.vcan-forced.vcan_run.${provider}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_run_test.sh ${PROJECT_SOURCE_DIR}/tools/vcan-run ${provider})
  set_tests_properties(hal.vcan-forced.vcan_run.${provider} PROPERTIES
    LABELS "hal;vcan-forced" TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()

# The parameter file: load/save/erase and the atomic replacement under SIGKILL at random points.
windhover_add_gtest(windhover_hal_file_param_storage_test
  SOURCES file_param_storage_test.cpp
  LIBS windhover_hal_linux_params windhover_app windhover_sim
  LABELS hal)
