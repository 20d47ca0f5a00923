# Tests of the flight loop (firmware/app) on memory boards.
windhover_add_gtest(app_loop_test
  SOURCES pilot_test.cpp safety_test.cpp safety_rates_test.cpp safety_transitions_test.cpp equivalence_test.cpp fc_node_test.cpp settings_test.cpp supervisor_test.cpp
  LIBS windhover_app windhover_hal_memory windhover_compiled_settings windhover_sim windhover_dronecan
  LABELS app)

# GetNodeInfo identity: SHA-256 / HMAC-SHA256 known answers, unique_id derivation, chip UID, and
# the answer on the wire as windhover-candump decodes it.
windhover_add_gtest(app_sensor_messages_test
  SOURCES sensor_messages_test.cpp
  LIBS windhover_app windhover_hal_memory windhover_dronecan
  LABELS app)

windhover_add_gtest(app_node_identity_test
  SOURCES node_identity_test.cpp node_info_wire_test.cpp
  LIBS windhover_app windhover_hal_memory windhover_dronecan windhover_candump
  LABELS app)

# The build revision behind GetNodeInfo's vcs_commit (cmake/WindhoverBuildRevision.cmake): a git
# checkout, a tarball, a tarball unpacked inside another checkout, and this build's header.
add_test(NAME app.build_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/build_revision_test
          -DHEADER=${WINDHOVER_BUILD_REVISION_HEADER} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_revision_test.cmake)
set_tests_properties(app.build_revision PROPERTIES LABELS app TIMEOUT 60)

# No flight source includes sil/ (the scripted test missions live there, behind the setpoint
# contract: docs/pilot.md).
add_test(NAME app.no_sil_in_flight_code
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/no_sil_in_flight_code.cmake)
set_tests_properties(app.no_sil_in_flight_code PROPERTIES LABELS app TIMEOUT 60)
# Every layer includes only what docs/architecture.md ("Layers") allows it.
add_test(NAME app.layering
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering.cmake)
set_tests_properties(app.layering PROPERTIES LABELS app TIMEOUT 60)

# Every sequence of safety inputs up to a depth (the test prints the depth, sequences and time).
# Depth 5 takes 4.9 s in Release and 10.9 s under gcc's ASan+UBSan here; sanitizer builds run
# depth 4 (48x fewer sequences) to leave CI's 2-core sanitizer run a wide margin.
windhover_add_gtest(app_safety_exhaustive_test
  SOURCES safety_exhaustive_test.cpp
  LIBS windhover_app windhover_hal_memory
  LABELS app)
if(WINDHOVER_SANITIZE OR WINDHOVER_FUZZ)
  target_compile_definitions(app_safety_exhaustive_test PRIVATE WINDHOVER_SAFETY_EXHAUSTIVE_DEPTH=4)
endif()

# Zero allocation: this binary replaces malloc and operator new, and compiles the control library
# itself with Eigen's run-time no-malloc switch and with assertions on, so the check is live.
add_executable(app_no_alloc_test no_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/counting_allocator.cpp
  ${PROJECT_SOURCE_DIR}/firmware/control/cascade.cpp
  ${PROJECT_SOURCE_DIR}/firmware/control/mixer.cpp
  ${PROJECT_SOURCE_DIR}/firmware/control/sliding_mode_channel.cpp)
windhover_strict_warnings(app_no_alloc_test)
target_compile_definitions(app_no_alloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC EIGEN_RUNTIME_NO_MALLOC_DEFINED=1)
target_compile_options(app_no_alloc_test PRIVATE -UNDEBUG)
target_link_libraries(app_no_alloc_test PRIVATE windhover_hal_memory windhover_sil_config windhover_sim_gains
  Eigen3::Eigen GTest::gtest GTest::gtest_main)
gtest_discover_tests(app_no_alloc_test PROPERTIES LABELS app)

# The parameter table, its stored form, staging into the loop and the parameter services through
# FcNode (docs/parameters.md).
windhover_add_gtest(app_params_test
  SOURCES params_test.cpp
  LIBS windhover_app windhover_hal_memory windhover_sim windhover_dronecan
  LABELS app)
target_compile_definitions(app_params_test PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Dynamic node ID allocation (docs/dna.md): the allocator's logic, its table and stored form (in
# memory and in a file), and the whole exchange between FcNode's allocator and allocatees over
# memory CAN ports through the codec and the transfer layer.
windhover_add_gtest(app_dna_test
  SOURCES dna_server_test.cpp dna_table_test.cpp dna_exchange_test.cpp
  LIBS windhover_app windhover_hal_memory windhover_hal_linux_params windhover_dronecan
  LABELS app)

# The generated parameter reference (tools/param-reference): every parameter described once, the
# units, the rows; and docs/parameters-reference.md equal to what the generator prints now.
windhover_add_gtest(app_param_reference_test
  SOURCES param_reference_test.cpp
  LIBS windhover_param_reference
  LABELS app)
# A script that starts the generator: host builds only (a cross build's binary runs only through
# the crosscompiling emulator, which a shell script does not use).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME app.param_reference_current
    COMMAND sh ${PROJECT_SOURCE_DIR}/tools/param-reference/check_reference.sh $<TARGET_FILE:windhover-param-reference>
            ${PROJECT_SOURCE_DIR}/docs/parameters-reference.md ${CMAKE_CURRENT_BINARY_DIR}/parameters-reference.md)
  set_tests_properties(app.param_reference_current PROPERTIES LABELS app TIMEOUT 60)
endif()
