// uavcan.equipment.esc.Status (DTID 1034), 110 bits = 14 bytes, always 3 frames (docs/dronecan.md):
//   uint32 error_count @0, float16 voltage @32, float16 current @48, float16 temperature @64,
//   int18 rpm @80, uint7 power_rating_pct @98, uint5 esc_index @105, 2 zero padding bits.
// Unknown float fields should be NaN (DSDL comment).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct EscStatus {
  static constexpr std::uint16_t kDataTypeId = 1034U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0xA9AF28AEA2FBB254ULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 14U;                // ceil(110 / 8)
  static constexpr std::size_t kMinPayloadBytes = 14U;
  static constexpr std::string_view kName = "uavcan.equipment.esc.Status";

  std::uint32_t error_count{0};      // resets when the motor restarts
  float voltage{0.0F};               // V
  float current{0.0F};               // A, negative when braking regeneratively
  float temperature{0.0F};           // K
  std::int32_t rpm{0};               // int18, signed like the command
  std::uint8_t power_rating_pct{0};  // uint7, 0..127 %
  std::uint8_t esc_index{0};         // uint5, index into RawCommand.cmd

  friend constexpr bool operator==(const EscStatus&, const EscStatus&) = default;
};

[[nodiscard]] EncodeResult encode(const EscStatus& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, EscStatus& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
