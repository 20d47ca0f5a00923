// uavcan.equipment.esc.RawCommand (DTID 1030): `int14[<=20] cmd`, tail-optimised, so the payload
// is ceil(14 * n / 8) bytes and a receiver takes n = payload_bits / 14 (docs/dronecan.md "TAO").
// Example (docs/dronecan.md): [8191, -8192, 4096, -1] -> FF 7C 02 00 04 3F FF (one frame).
// Commands outside [-8192, 8191] are saturated on encode (DSDL default cast mode, as pydronecan;
// dronecan_dsdlc would send the low 14 bits: 10000 -> -6384).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/bounded_array.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct EscRawCommand {
  static constexpr std::uint16_t kDataTypeId = 1030U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0x217F5C87D7EC951DULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 36U;                // ceil(285 / 8), docs/dronecan.md max bits
  static constexpr std::size_t kMinPayloadBytes = 0U;                 // empty array
  static constexpr std::string_view kName = "uavcan.equipment.esc.RawCommand";
  static constexpr std::size_t kMaxEscCount = 20U;
  static constexpr unsigned kCommandBits = 14U;
  static constexpr std::int16_t kMinCommand = -8192;
  static constexpr std::int16_t kMaxCommand = 8191;

  /// Normalised setpoints in [-8192, 8191]; 0 = stop, positive = forward rotation.
  BoundedArray<std::int16_t, kMaxEscCount> cmd{};

  friend constexpr bool operator==(const EscRawCommand&, const EscRawCommand&) = default;
};

[[nodiscard]] EncodeResult encode(const EscRawCommand& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
/// Surplus bits below one 14-bit element are padding; more than 20 elements is kArrayTooLong.
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, EscRawCommand& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
