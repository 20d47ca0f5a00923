// windhover.sil.VehicleState (vendor DTID 20917, dsdl/windhover/sil/20917.VehicleState.uavcan),
// 376 bits = 47 bytes, 7 frames: the state estimate the SIL plant node sends to the flight
// controller. uint32 sequence @0, float32[3] position_m @32, float32[3] velocity_m_s @128,
// float32[3] attitude_rad @224, float16[3] body_rate_rad_s @320, uint8 flags @368.
// Signature from windhover-dsdl-signature.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct VehicleState {
  // A vendor ID no published DSDL type uses (tests/protocol/vendor_id_test.cpp), so that the state
  // cannot be mistaken for another vendor's message, e.g. Hobbywing's RawCommand at 20100.
  static constexpr std::uint16_t kDataTypeId = 20917U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0xEA1BC4ED7EFAB876ULL;  // windhover-dsdl-signature
  static constexpr std::size_t kMaxPayloadBytes = 47U;
  static constexpr std::size_t kMinPayloadBytes = 47U;
  static constexpr std::string_view kName = "windhover.sil.VehicleState";

  static constexpr std::uint8_t kFlagValid = 1U;

  std::uint32_t sequence{0};  // the plant's step number
  std::array<float, 3> position_m{};
  std::array<float, 3> velocity_m_s{};
  std::array<float, 3> attitude_rad{};
  std::array<float, 3> body_rate_rad_s{};  // float16 on the wire
  std::uint8_t flags{0};

  friend constexpr bool operator==(const VehicleState&, const VehicleState&) = default;
};

[[nodiscard]] EncodeResult encode(const VehicleState& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, VehicleState& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
