// uavcan.protocol.NodeStatus (DTID 341): uptime, health and mode, published by every node at
// 2..1000 ms. Layout (docs/dronecan.md, 56 bits): uint32 uptime_sec @0, uint2 health @32, uint3 mode @34,
// uint3 sub_mode @37, uint16 vendor_specific_status_code @40.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct NodeStatus {
  static constexpr std::uint16_t kDataTypeId = 341U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0x0F0868D0C1A7C6F1ULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 7U;
  static constexpr std::size_t kMinPayloadBytes = 7U;
  static constexpr std::string_view kName = "uavcan.protocol.NodeStatus";

  static constexpr std::uint16_t kMaxBroadcastingPeriodMs = 1000U;
  static constexpr std::uint16_t kMinBroadcastingPeriodMs = 2U;
  static constexpr std::uint16_t kOfflineTimeoutMs = 3000U;

  static constexpr std::uint8_t kHealthOk = 0U;
  static constexpr std::uint8_t kHealthWarning = 1U;
  static constexpr std::uint8_t kHealthError = 2U;
  static constexpr std::uint8_t kHealthCritical = 3U;

  static constexpr std::uint8_t kModeOperational = 0U;
  static constexpr std::uint8_t kModeInitialization = 1U;
  static constexpr std::uint8_t kModeMaintenance = 2U;
  static constexpr std::uint8_t kModeSoftwareUpdate = 3U;
  static constexpr std::uint8_t kModeOffline = 7U;

  std::uint32_t uptime_sec{0};
  std::uint8_t health{kHealthOk};       // uint2 (saturated on encode)
  std::uint8_t mode{kModeOperational};  // uint3
  std::uint8_t sub_mode{0};             // uint3, keep 0
  std::uint16_t vendor_specific_status_code{0};

  friend constexpr bool operator==(const NodeStatus&, const NodeStatus&) = default;
};

/// Field-level codec (NodeStatus is nested in GetNodeInfo's response).
void write_fields(BitWriter& writer, const NodeStatus& message) noexcept;
void read_fields(BitReader& reader, NodeStatus& message) noexcept;

[[nodiscard]] EncodeResult encode(const NodeStatus& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, NodeStatus& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
