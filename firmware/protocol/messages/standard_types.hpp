// The DroneCAN types Windhover implements, and their acceptance-table entries in one place.
// Adding a type (e.g. the vendor state message) = its header here + one line in the table.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

#include "firmware/protocol/messages/ahrs_solution.hpp"
#include "firmware/protocol/messages/arming_status.hpp"
#include "firmware/protocol/messages/esc_raw_command.hpp"
#include "firmware/protocol/messages/esc_status.hpp"
#include "firmware/protocol/messages/get_node_info.hpp"
#include "firmware/protocol/messages/node_status.hpp"
#include "firmware/protocol/messages/vehicle_state.hpp"
#include "firmware/protocol/receiver.hpp"

namespace windhover::dronecan {

/// Acceptance-table entries for every type in firmware/protocol/messages (the vendor
/// windhover.sil.VehicleState included).
inline constexpr std::array kStandardAcceptedTypes{
    accepted_type_of<NodeStatus>(),    accepted_type_of<GetNodeInfoRequest>(), accepted_type_of<GetNodeInfoResponse>(),
    accepted_type_of<EscRawCommand>(), accepted_type_of<EscStatus>(),          accepted_type_of<ArmingStatus>(),
    accepted_type_of<AhrsSolution>(), accepted_type_of<VehicleState>()};

/// The largest kMaxPayloadBytes of a table: the receiver buffer size it needs.
[[nodiscard]] constexpr std::size_t max_payload_bytes_of(std::span<const AcceptedType> types) {
  std::size_t largest = 0U;
  for (const AcceptedType& type : types) {
    largest = std::max<std::size_t>(largest, type.max_payload_bytes);
  }
  return largest;
}

}  // namespace windhover::dronecan
