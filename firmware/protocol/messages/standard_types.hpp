// The DroneCAN types Windhover implements, and their acceptance-table entries in one place.
// Adding a type (e.g. the vendor state message) = its header here + one line in the table.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

#include "firmware/protocol/messages/ahrs_solution.hpp"
#include "firmware/protocol/messages/arming_status.hpp"
#include "firmware/protocol/messages/dynamic_node_id_allocation.hpp"
#include "firmware/protocol/messages/esc_raw_command.hpp"
#include "firmware/protocol/messages/esc_status.hpp"
#include "firmware/protocol/messages/external_pose.hpp"
#include "firmware/protocol/messages/get_node_info.hpp"
#include "firmware/protocol/messages/get_transport_stats.hpp"
#include "firmware/protocol/messages/gnss_fix2.hpp"
#include "firmware/protocol/messages/magnetic_field_strength2.hpp"
#include "firmware/protocol/messages/node_status.hpp"
#include "firmware/protocol/messages/param_execute_opcode.hpp"
#include "firmware/protocol/messages/param_get_set.hpp"
#include "firmware/protocol/messages/raw_imu.hpp"
#include "firmware/protocol/messages/rc_input.hpp"
#include "firmware/protocol/messages/restart_node.hpp"
#include "firmware/protocol/messages/static_pressure.hpp"
#include "firmware/protocol/messages/static_temperature.hpp"
#include "firmware/protocol/messages/vehicle_state.hpp"
#include "firmware/protocol/receiver.hpp"

namespace windhover::dronecan {

/// Acceptance-table entries for every type in firmware/protocol/messages (the vendor
/// windhover.sil.VehicleState and windhover.sil.ExternalPose included). GetNodeInfo.Response stays
/// the largest (377 B; param.GetSet.Response is 371 B), so receiver buffers sized by it still fit.
inline constexpr std::array kStandardAcceptedTypes{accepted_type_of<NodeStatus>(),
                                                   accepted_type_of<GetNodeInfoRequest>(),
                                                   accepted_type_of<GetNodeInfoResponse>(),
                                                   accepted_type_of<EscRawCommand>(),
                                                   accepted_type_of<EscStatus>(),
                                                   accepted_type_of<ArmingStatus>(),
                                                   accepted_type_of<AhrsSolution>(),
                                                   accepted_type_of<VehicleState>(),
                                                   accepted_type_of<RawImu>(),
                                                   accepted_type_of<StaticPressure>(),
                                                   accepted_type_of<StaticTemperature>(),
                                                   accepted_type_of<MagneticFieldStrength2>(),
                                                   accepted_type_of<GnssFix2>(),
                                                   accepted_type_of<ExternalPose>(),
                                                   accepted_type_of<ParamGetSetRequest>(),
                                                   accepted_type_of<ParamGetSetResponse>(),
                                                   accepted_type_of<ParamExecuteOpcodeRequest>(),
                                                   accepted_type_of<ParamExecuteOpcodeResponse>(),
                                                   accepted_type_of<RestartNodeRequest>(),
                                                   accepted_type_of<RestartNodeResponse>(),
                                                   accepted_type_of<GetTransportStatsRequest>(),
                                                   accepted_type_of<GetTransportStatsResponse>(),
                                                   accepted_type_of<RcInput>(),
                                                   accepted_type_of<DynamicNodeIdAllocation>()};

/// The largest kMaxPayloadBytes of a table: the receiver buffer size it needs.
[[nodiscard]] constexpr std::size_t max_payload_bytes_of(std::span<const AcceptedType> types) {
  std::size_t largest = 0U;
  for (const AcceptedType& type : types) {
    largest = std::max<std::size_t>(largest, type.max_payload_bytes);
  }
  return largest;
}

}  // namespace windhover::dronecan
