# Tests of firmware/protocol (windhover_dronecan) and of the host tools in tools/candump.
# Vectors come from docs/dronecan.md, the UAVCAN v0 specification and independent
# computations noted next to each vector.

windhover_add_gtest(protocol_codec_test
  SOURCES crc_test.cpp can_id_test.cpp bit_codec_test.cpp float16_test.cpp
  LIBS windhover_dronecan
  LABELS protocol)

windhover_add_gtest(protocol_messages_test
  SOURCES messages_test.cpp
  LIBS windhover_dronecan
  LABELS protocol)

# The sensor messages (RawIMU, StaticPressure, StaticTemperature, MagneticFieldStrength2, Fix2) and
# the vendor ExternalPose; bytes hand-computed and cross-checked with data/make_example_candump.py's
# packer.
windhover_add_gtest(protocol_sensor_messages_test
  SOURCES sensor_messages_test.cpp
  LIBS windhover_dronecan
  LABELS protocol)

# The operator-facing types (param.GetSet with its unions, param.ExecuteOpcode, RestartNode,
# GetTransportStats, rc.RCInput, dynamic_node_id.Allocation); bytes hand-computed, some cross-checked
# with data/make_example_candump.py's packer.
windhover_add_gtest(protocol_operator_messages_test
  SOURCES operator_messages_test.cpp
  LIBS windhover_dronecan
  LABELS protocol)

windhover_add_gtest(protocol_transfer_test
  SOURCES transfer_tx_test.cpp transfer_fd_test.cpp receiver_test.cpp receiver_property_test.cpp
  LIBS windhover_dronecan
  LABELS protocol)

# Counts operator new calls while frames are encoded, split and reassembled: must stay 0.
windhover_add_gtest(protocol_no_heap_test
  SOURCES no_heap_test.cpp
  LIBS windhover_dronecan
  LABELS protocol)

# The static library must not reference the heap, exceptions, RTTI, stdio or a clock.
add_test(NAME protocol_library_has_no_forbidden_symbols
  COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:windhover_dronecan> -DNM=${CMAKE_NM}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_forbidden_symbols.cmake)
set_tests_properties(protocol_library_has_no_forbidden_symbols PROPERTIES LABELS protocol)

# The tools are built with the SIL part of the tree (tools/ is added only then).
if(TARGET windhover_candump AND TARGET windhover_dsdl_signature)
  windhover_add_gtest(protocol_tools_test
    SOURCES dsdl_signature_test.cpp candump_decoder_test.cpp vendor_id_test.cpp
    LIBS windhover_candump windhover_dsdl_signature
    LABELS protocol)
  target_compile_definitions(protocol_tools_test PRIVATE
    WINDHOVER_DSDL_DIR="${PROJECT_SOURCE_DIR}/firmware/protocol/dsdl"
    WINDHOVER_PROTOCOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

  # The command-line programs themselves: --help works, the example log decodes.
  add_test(NAME windhover_candump_help COMMAND windhover-candump --help)
  add_test(NAME windhover_candump_example_log
    COMMAND windhover-candump ${CMAKE_CURRENT_SOURCE_DIR}/data/example.candump)
  set_tests_properties(windhover_candump_example_log PROPERTIES
    PASS_REGULAR_EXPRESSION "RawCommand tid=5 cmd=\\[8191,-8192,4096,-1\\]")
  add_test(NAME windhover_dsdl_signature_esc_status
    COMMAND windhover-dsdl-signature uavcan.equipment.esc.Status)
  set_tests_properties(windhover_dsdl_signature_esc_status PROPERTIES
    PASS_REGULAR_EXPRESSION "data_type_signature: 0xA9AF28AEA2FBB254")
  set_tests_properties(windhover_candump_help windhover_candump_example_log
    windhover_dsdl_signature_esc_status PROPERTIES LABELS protocol)
endif()
