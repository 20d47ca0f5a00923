// uavcan.protocol.dynamic_node_id.Allocation (message DTID 1): dynamic node ID allocation, sent
// anonymously by a node without an ID (the allocatee) and by the allocator
// (firmware/protocol/dsdl/uavcan/protocol/dynamic_node_id/1.Allocation.uavcan; docs/dronecan.md).
//   uint7 node_id                   @0  preferred ID (anonymous) / allocated ID (from the allocator)
//   bool first_part_of_unique_id    @7  first-stage request (anonymous only)
//   uint8[<=16] unique_id           @8  tail-optimised (last field): no prefix, count = bytes left
// Sizes (docs/dronecan.md): 1 + n bytes; a request stage carries at most 6 unique-ID bytes (7 B, one frame:
// anonymous transfers must be single-frame); the allocator's full 16-byte reply is 17 B, 3 frames.
// docs/dronecan.md's max bits (141) count the 5-bit prefix TAO leaves out: kMaxPayloadBytes = ceil(141/8).
// On the wire an anonymous frame carries only dtid & 3 (= 1) and a random discriminator
// (can_id.hpp make_anonymous_can_id).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/bounded_array.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct DynamicNodeIdAllocation {
  static constexpr std::uint16_t kDataTypeId = 1U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0x0B2A812620A11D40ULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 18U;                // ceil(141 / 8)
  static constexpr std::size_t kMinPayloadBytes = 1U;                 // node_id + flag, no id bytes
  static constexpr std::string_view kName = "uavcan.protocol.dynamic_node_id.Allocation";
  static constexpr std::size_t kMaxUniqueIdLength = 16U;
  static constexpr unsigned kNodeIdBits = 7U;

  // The protocol's timings and limits (DSDL constants; advisory, higher bounds are fine).
  static constexpr std::uint16_t kMaxRequestPeriodMs = 1000U;  // request period Trequest, upper bound
  static constexpr std::uint16_t kMinRequestPeriodMs = 600U;   // lower bound, >= kFollowupTimeoutMs
  static constexpr std::uint16_t kMaxFollowupDelayMs = 400U;   // follow-up delay Tfollowup, upper bound
  static constexpr std::uint16_t kMinFollowupDelayMs = 0U;
  static constexpr std::uint16_t kFollowupTimeoutMs = 500U;          // the allocator forgets a request after this
  static constexpr std::uint8_t kMaxLengthOfUniqueIdInRequest = 6U;  // keeps a request single-frame
  static constexpr std::uint8_t kAnyNodeId = 0U;                     // node_id of a request without preference

  std::uint8_t node_id{kAnyNodeId};  // uint7 (saturated on encode)
  bool first_part_of_unique_id{false};
  BoundedArray<std::uint8_t, kMaxUniqueIdLength> unique_id{};

  friend constexpr bool operator==(const DynamicNodeIdAllocation&, const DynamicNodeIdAllocation&) = default;
};

[[nodiscard]] EncodeResult encode(const DynamicNodeIdAllocation& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
/// kTruncated if empty; more than 16 unique-ID bytes is kArrayTooLong.
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, DynamicNodeIdAllocation& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
