// The 29-bit CAN identifier of DroneCAN (UAVCAN v0 spec section 4.2.1 "CAN ID"; docs/dronecan.md "CAN ID"):
//   message   : prio<<24 | dtid<<8 | src                                  (bit 7 = 0)
//   anonymous : prio<<24 | discriminator<<10 | (dtid & 3)<<8 | 0          (src 0, bit 7 = 0)
//   service   : prio<<24 | dtid<<16 | request<<15 | dst<<8 | 1<<7 | src   (bit 7 = 1)
#pragma once

#include <cstdint>
#include <optional>

namespace windhover::dronecan {

/// What a transfer is: a broadcast message or one half of a service call.
enum class TransferKind : std::uint8_t { kMessage, kServiceRequest, kServiceResponse };

inline constexpr std::uint32_t kCanIdMask = 0x1FFFFFFFU;         // 29-bit extended identifier
inline constexpr std::uint8_t kMaxPriority = 31U;                // 0 = highest, 31 = lowest
inline constexpr std::uint8_t kMaxNodeId = 127U;                 // 7-bit node id; 0 = anonymous
inline constexpr std::uint32_t kMaxMessageDataTypeId = 0xFFFFU;  // 16 bits in a message ID
inline constexpr std::uint32_t kMaxServiceDataTypeId = 0xFFU;    // 8 bits in a service ID
inline constexpr std::uint32_t kMaxDiscriminator = 0x3FFFU;      // 14 bits, anonymous messages
inline constexpr std::uint8_t kAnonymousNodeId = 0U;

/// Everything a CAN identifier says. For messages `destination_node_id` is 0 (broadcast); for
/// anonymous messages `source_node_id` is 0, only the low 2 bits of the data type id are on the
/// wire and `discriminator` holds the 14 random bits above them.
struct CanId {
  std::uint8_t priority{0};
  TransferKind kind{TransferKind::kMessage};
  std::uint16_t data_type_id{0};
  std::uint8_t source_node_id{0};
  std::uint8_t destination_node_id{0};
  std::uint16_t discriminator{0};

  [[nodiscard]] constexpr bool anonymous() const noexcept {
    return kind == TransferKind::kMessage && source_node_id == kAnonymousNodeId;
  }
  friend constexpr bool operator==(const CanId&, const CanId&) = default;
};

/// Message identifier; nullopt if a field is out of range (priority > 31, source not 1..127).
[[nodiscard]] constexpr std::optional<std::uint32_t> make_message_can_id(std::uint8_t priority,
                                                                         std::uint16_t data_type_id,
                                                                         std::uint8_t source_node_id) noexcept {
  if (priority > kMaxPriority || source_node_id == kAnonymousNodeId || source_node_id > kMaxNodeId) {
    return std::nullopt;
  }
  return (std::uint32_t{priority} << 24U) | (std::uint32_t{data_type_id} << 8U) | std::uint32_t{source_node_id};
}

/// Anonymous message identifier (source 0); nullopt if priority > 31 or discriminator > 14 bits.
/// Only `data_type_id & 3` goes on the wire (spec 4.2.1: anonymous transfers carry 2 DTID bits).
[[nodiscard]] constexpr std::optional<std::uint32_t> make_anonymous_can_id(std::uint8_t priority,
                                                                           std::uint16_t discriminator,
                                                                           std::uint16_t data_type_id) noexcept {
  if (priority > kMaxPriority || discriminator > kMaxDiscriminator) {
    return std::nullopt;
  }
  return (std::uint32_t{priority} << 24U) | (std::uint32_t{discriminator} << 10U) |
         ((std::uint32_t{data_type_id} & 3U) << 8U);
}

/// Service identifier; nullopt if priority > 31, dtid > 255, or a node id is not 1..127.
[[nodiscard]] constexpr std::optional<std::uint32_t> make_service_can_id(std::uint8_t priority,
                                                                         std::uint16_t data_type_id, bool request,
                                                                         std::uint8_t destination_node_id,
                                                                         std::uint8_t source_node_id) noexcept {
  const auto valid_node = [](std::uint8_t node) { return node != kAnonymousNodeId && node <= kMaxNodeId; };
  if (priority > kMaxPriority || data_type_id > kMaxServiceDataTypeId || !valid_node(destination_node_id) ||
      !valid_node(source_node_id)) {
    return std::nullopt;
  }
  return (std::uint32_t{priority} << 24U) | (std::uint32_t{data_type_id} << 16U) |
         (std::uint32_t{request ? 1U : 0U} << 15U) | (std::uint32_t{destination_node_id} << 8U) | (1U << 7U) |
         std::uint32_t{source_node_id};
}

/// Composes the identifier for `id` (dispatching on kind and anonymity); nullopt when out of range.
[[nodiscard]] constexpr std::optional<std::uint32_t> make_can_id(const CanId& id) noexcept {
  switch (id.kind) {
    case TransferKind::kMessage:
      return id.anonymous() ? make_anonymous_can_id(id.priority, id.discriminator, id.data_type_id)
                            : make_message_can_id(id.priority, id.data_type_id, id.source_node_id);
    case TransferKind::kServiceRequest:
    case TransferKind::kServiceResponse:
      return make_service_can_id(id.priority, id.data_type_id, id.kind == TransferKind::kServiceRequest,
                                 id.destination_node_id, id.source_node_id);
  }
  return std::nullopt;
}

/// Splits a 29-bit identifier. nullopt if bits above 28 are set or a service frame names node 0
/// as its source or destination (services are never anonymous, spec 4.2.1).
[[nodiscard]] constexpr std::optional<CanId> parse_can_id(std::uint32_t can_id) noexcept {
  if ((can_id & ~kCanIdMask) != 0U) {
    return std::nullopt;
  }
  CanId id;
  id.priority = static_cast<std::uint8_t>((can_id >> 24U) & 0x1FU);
  id.source_node_id = static_cast<std::uint8_t>(can_id & 0x7FU);
  const bool service = (can_id & (1U << 7U)) != 0U;
  if (service) {
    id.kind = ((can_id >> 15U) & 1U) != 0U ? TransferKind::kServiceRequest : TransferKind::kServiceResponse;
    id.data_type_id = static_cast<std::uint16_t>((can_id >> 16U) & 0xFFU);
    id.destination_node_id = static_cast<std::uint8_t>((can_id >> 8U) & 0x7FU);
    if (id.source_node_id == kAnonymousNodeId || id.destination_node_id == kAnonymousNodeId) {
      return std::nullopt;
    }
    return id;
  }
  id.kind = TransferKind::kMessage;
  if (id.source_node_id == kAnonymousNodeId) {
    id.data_type_id = static_cast<std::uint16_t>((can_id >> 8U) & 3U);
    id.discriminator = static_cast<std::uint16_t>((can_id >> 10U) & kMaxDiscriminator);
  } else {
    id.data_type_id = static_cast<std::uint16_t>((can_id >> 8U) & 0xFFFFU);
  }
  return id;
}

}  // namespace windhover::dronecan
