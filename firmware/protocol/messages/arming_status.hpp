// uavcan.equipment.safety.ArmingStatus (DTID 1100): `uint8 status`, one byte, one frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct ArmingStatus {
  static constexpr std::uint16_t kDataTypeId = 1100U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0x8700F375556A8003ULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 1U;
  static constexpr std::size_t kMinPayloadBytes = 1U;
  static constexpr std::string_view kName = "uavcan.equipment.safety.ArmingStatus";

  static constexpr std::uint8_t kStatusDisarmed = 0U;
  static constexpr std::uint8_t kStatusFullyArmed = 255U;

  std::uint8_t status{kStatusDisarmed};  // values in between: partially armed (DSDL)

  friend constexpr bool operator==(const ArmingStatus&, const ArmingStatus&) = default;
};

[[nodiscard]] EncodeResult encode(const ArmingStatus& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, ArmingStatus& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
