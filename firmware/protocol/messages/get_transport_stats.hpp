// uavcan.protocol.GetTransportStats (service DTID 4): a node's transfer and CAN frame counters
// (firmware/protocol/dsdl/uavcan/protocol/4.GetTransportStats.uavcan, CANIfaceStats.uavcan).
//   Request: empty (0 B, 1 frame).
//   Response (byte-aligned throughout):
//     uint48 transfers_tx @0, uint48 transfers_rx @48, uint48 transfer_errors @96
//     CANIfaceStats[<=3] can_iface_stats @144: tail-optimised (last field), no length prefix; each
//       element is 144 bits (18 B): uint48 frames_tx, uint48 frames_rx, uint48 errors
// Sizes (docs/dronecan.md): no interface 18 B (3 frames), 1 interface 36 B (6 frames), 3 interfaces 72 B
// (11 frames). docs/dronecan.md's max bits (578) count the 2-bit prefix TAO leaves out: kMaxPayloadBytes =
// ceil(578 / 8) = 73.
// Decoding the tail array follows the composite rule of message_codec.hpp (elements are read while
// 8 or more bits are left): bytes after the last whole element are a partial element, kTruncated.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/bounded_array.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct CanIfaceStats {
  static constexpr std::uint64_t kSignature = 0x13B106F0C44CA350ULL;  // docs/dronecan.md, nested type
  static constexpr std::string_view kName = "uavcan.protocol.CANIfaceStats";
  static constexpr unsigned kBits = 144U;

  std::uint64_t frames_tx{0};  // uint48 (saturated on encode)
  std::uint64_t frames_rx{0};  // uint48
  std::uint64_t errors{0};     // uint48

  friend constexpr bool operator==(const CanIfaceStats&, const CanIfaceStats&) = default;
};

struct GetTransportStatsRequest {
  static constexpr std::uint16_t kDataTypeId = 4U;
  static constexpr TransferKind kKind = TransferKind::kServiceRequest;
  static constexpr std::uint64_t kSignature = 0xBE6F76A7EC312B04ULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 0U;
  static constexpr std::size_t kMinPayloadBytes = 0U;
  static constexpr std::string_view kName = "uavcan.protocol.GetTransportStats.Request";

  friend constexpr bool operator==(const GetTransportStatsRequest&, const GetTransportStatsRequest&) = default;
};

struct GetTransportStatsResponse {
  static constexpr std::uint16_t kDataTypeId = 4U;
  static constexpr TransferKind kKind = TransferKind::kServiceResponse;
  static constexpr std::uint64_t kSignature = GetTransportStatsRequest::kSignature;
  static constexpr std::size_t kMaxPayloadBytes = 73U;  // ceil(578 / 8)
  static constexpr std::size_t kMinPayloadBytes = 18U;  // 144 bits, no interface
  static constexpr std::string_view kName = "uavcan.protocol.GetTransportStats.Response";
  static constexpr std::size_t kMaxIfaceCount = 3U;
  static constexpr unsigned kCounterBits = 48U;

  std::uint64_t transfers_tx{0};     // uint48 (saturated on encode)
  std::uint64_t transfers_rx{0};     // uint48
  std::uint64_t transfer_errors{0};  // uint48
  BoundedArray<CanIfaceStats, kMaxIfaceCount> can_iface_stats{};

  friend constexpr bool operator==(const GetTransportStatsResponse&, const GetTransportStatsResponse&) = default;
};

void write_fields(BitWriter& writer, const CanIfaceStats& stats) noexcept;
void read_fields(BitReader& reader, CanIfaceStats& stats) noexcept;

[[nodiscard]] EncodeResult encode(const GetTransportStatsRequest& request, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
/// The request has no fields; any payload decodes (surplus bytes are ignored).
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, GetTransportStatsRequest& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] EncodeResult encode(const GetTransportStatsResponse& response, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
/// kTruncated (shorter than 18 B, or a partial interface element), kArrayTooLong (a 4th element).
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, GetTransportStatsResponse& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
