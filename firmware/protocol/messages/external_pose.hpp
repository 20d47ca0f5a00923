// windhover.sil.ExternalPose (vendor DTID 20918, dsdl/windhover/sil/20918.ExternalPose.uavcan),
// 256 bits = 32 bytes, 5 frames: a pose measured outside the vehicle (motion capture), for the
// flight controller to fuse as an external position source. World frame x north, y west, z up.
//   uavcan.Timestamp timestamp @0 (truncated uint56 usec, measurement time),
//   float32[3] position_m @56, float16[3] position_std_m @152, float32 yaw_rad @200,
//   float16 yaw_std_rad @232, bool yaw_valid @248, void7 @249.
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

struct ExternalPose {
  // A vendor ID no published DSDL type uses (tests/protocol/vendor_id_test.cpp).
  static constexpr std::uint16_t kDataTypeId = 20918U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0x2FDA981EA118B8FBULL;  // windhover-dsdl-signature
  static constexpr std::size_t kMaxPayloadBytes = 32U;
  static constexpr std::size_t kMinPayloadBytes = 32U;
  static constexpr std::string_view kName = "windhover.sil.ExternalPose";
  static constexpr std::uint64_t kTimestampUnknown = 0U;

  std::uint64_t timestamp_usec{kTimestampUnknown};  // uint56, truncated; when the pose was measured
  std::array<float, 3> position_m{};                // m, float32, world x north, y west, z up
  std::array<float, 3> position_std_m{};            // m, float16, 1-sigma per axis
  float yaw_rad{0.0F};      // rad, float32, about world z up from x north, positive towards y west
  float yaw_std_rad{0.0F};  // rad, float16, 1-sigma
  bool yaw_valid{false};    // false: ignore yaw_rad and yaw_std_rad

  friend constexpr bool operator==(const ExternalPose&, const ExternalPose&) = default;
};

[[nodiscard]] EncodeResult encode(const ExternalPose& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, ExternalPose& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
