// uavcan.equipment.ahrs.Solution (DTID 1000): attitude, rates and acceleration in the body frame.
// Layout (firmware/protocol/dsdl/uavcan/equipment/ahrs/1000.Solution.uavcan):
//   uavcan.Timestamp timestamp        truncated uint56 usec
//   float16[4] orientation_xyzw
//   void4
//   float16[<=9] orientation_covariance          4-bit length prefix
//   float16[3] angular_velocity                  rad/s
//   void4
//   float16[<=9] angular_velocity_covariance     4-bit length prefix
//   float16[3] linear_acceleration               m/s^2
//   float16[<=9] linear_acceleration_covariance  tail-optimised (last field)
// Without covariances: 232 bits = 29 bytes, 5 frames (docs/dronecan.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/bounded_array.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct AhrsSolution {
  static constexpr std::uint16_t kDataTypeId = 1000U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0x72A63A3C6F41FA9BULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 84U;                // ceil(668 / 8), docs/dronecan.md max bits
  static constexpr std::size_t kMinPayloadBytes = 29U;                // no covariances (both 4-bit prefixes)
  static constexpr std::string_view kName = "uavcan.equipment.ahrs.Solution";
  static constexpr std::size_t kMaxCovarianceLength = 9U;
  static constexpr std::uint64_t kTimestampUnknown = 0U;

  using Covariance = BoundedArray<float, kMaxCovarianceLength>;

  std::uint64_t timestamp_usec{kTimestampUnknown};  // uint56, truncated cast mode
  std::array<float, 4> orientation_xyzw{0.0F, 0.0F, 0.0F, 1.0F};
  Covariance orientation_covariance{};
  std::array<float, 3> angular_velocity{};  // rad/s, body frame
  Covariance angular_velocity_covariance{};
  std::array<float, 3> linear_acceleration{};  // m/s^2, body frame
  Covariance linear_acceleration_covariance{};

  friend constexpr bool operator==(const AhrsSolution&, const AhrsSolution&) = default;
};

[[nodiscard]] EncodeResult encode(const AhrsSolution& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, AhrsSolution& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
