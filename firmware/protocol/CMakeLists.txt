# windhover_dronecan: allocation-free DroneCAN (UAVCAN v0) for the flight code.
# CAN IDs, bit codec, float16, CRCs, transfer TX/RX and the message codecs. No heap, no exceptions,
# no RTTI, no IO, no clock (callers pass now_us). Builds for every board.
add_library(windhover_dronecan STATIC
  bit_codec.cpp
  transfer.cpp
  receiver.cpp
  messages/node_status.cpp
  messages/get_node_info.cpp
  messages/esc_raw_command.cpp
  messages/esc_status.cpp
  messages/arming_status.cpp
  messages/ahrs_solution.cpp
  messages/vehicle_state.cpp
  messages/raw_imu.cpp
  messages/static_pressure.cpp
  messages/static_temperature.cpp
  messages/magnetic_field_strength2.cpp
  messages/gnss_fix2.cpp
  messages/external_pose.cpp
  messages/param_value.cpp
  messages/param_get_set.cpp
  messages/param_execute_opcode.cpp
  messages/restart_node.cpp
  messages/get_transport_stats.cpp
  messages/rc_input.cpp
  messages/dynamic_node_id_allocation.cpp
)
target_include_directories(windhover_dronecan PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(windhover_dronecan PUBLIC cxx_std_20)
windhover_firmware_target(windhover_dronecan)

