// uavcan.equipment.ahrs.MagneticFieldStrength2 (DTID 1002): magnetometer reading in the body
// frame, in gauss (SI units are avoided because of float16's range, DSDL comment).
// Layout (firmware/protocol/dsdl/uavcan/equipment/ahrs/1002.MagneticFieldStrength2.uavcan):
//   uint8 sensor_id                             @0
//   float16[3] magnetic_field_ga                @8   Ga
//   float16[<=9] magnetic_field_covariance      @56  tail-optimised (last field): no length
//                                                    prefix, count = bits left / 16
// Without covariance: 56 bits = 7 bytes, one frame; with 9 entries 25 bytes, 4 frames. The DSDL's
// max bits (204) count the 4-bit prefix TAO leaves out; kMaxPayloadBytes = ceil(204 / 8).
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

struct MagneticFieldStrength2 {
  static constexpr std::uint16_t kDataTypeId = 1002U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0xB6AC0C442430297EULL;  // pinned by dsdl_signature_test
  static constexpr std::size_t kMaxPayloadBytes = 26U;                // ceil(204 / 8)
  static constexpr std::size_t kMinPayloadBytes = 7U;                 // no covariance
  static constexpr std::string_view kName = "uavcan.equipment.ahrs.MagneticFieldStrength2";
  static constexpr std::size_t kMaxCovarianceLength = 9U;

  std::uint8_t sensor_id{0};                                              // which magnetometer of the node
  std::array<float, 3> magnetic_field_ga{};                               // Ga, float16, body frame x, y, z
  BoundedArray<float, kMaxCovarianceLength> magnetic_field_covariance{};  // Ga^2

  friend constexpr bool operator==(const MagneticFieldStrength2&, const MagneticFieldStrength2&) = default;
};

[[nodiscard]] EncodeResult encode(const MagneticFieldStrength2& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, MagneticFieldStrength2& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
