// uavcan.equipment.ahrs.RawIMU (DTID 1003): raw gyro and accelerometer samples in the body frame.
// Layout (firmware/protocol/dsdl/uavcan/equipment/ahrs/1003.RawIMU.uavcan):
//   uavcan.Timestamp timestamp           @0    truncated uint56 usec
//   float32 integration_interval         @56   s
//   float16[3] rate_gyro_latest          @88   rad/s
//   float32[3] rate_gyro_integral        @136  rad
//   float16[3] accelerometer_latest      @232  m/s^2
//   float32[3] accelerometer_integral    @280  m/s
//   float16[<=36] covariance             @376  tail-optimised (last field): no length prefix,
//                                              count = bits left / 16
// All fields are byte-aligned. Without covariance: 376 bits = 47 bytes, 7 frames; with all 36
// covariance entries 119 bytes, 18 frames. The DSDL's max bits (958) count the 6-bit length prefix
// that TAO leaves out on classic CAN; kMaxPayloadBytes is ceil(958 / 8) as dronecan_dsdlc's.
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

struct RawImu {
  static constexpr std::uint16_t kDataTypeId = 1003U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0x8280632C40E574B5ULL;  // pinned by dsdl_signature_test
  static constexpr std::size_t kMaxPayloadBytes = 120U;               // ceil(958 / 8)
  static constexpr std::size_t kMinPayloadBytes = 47U;                // no covariance
  static constexpr std::string_view kName = "uavcan.equipment.ahrs.RawIMU";
  static constexpr std::size_t kMaxCovarianceLength = 36U;
  static constexpr std::uint64_t kTimestampUnknown = 0U;

  std::uint64_t timestamp_usec{kTimestampUnknown};  // uint56, truncated cast mode; bus time base
  float integration_interval{0.0F};                 // s; <= 0: no integrated samples, only the latest ones are valid
  std::array<float, 3> rate_gyro_latest{};          // rad/s, float16: roll, pitch, yaw rate
  std::array<float, 3> rate_gyro_integral{};        // rad, float32
  std::array<float, 3> accelerometer_latest{};      // m/s^2, float16: forward, right, down
  std::array<float, 3> accelerometer_integral{};    // m/s, float32
  // Diagonal order roll rate, pitch rate, yaw rate ((rad/s)^2), forward, rightward, downward
  // acceleration ((m/s^2)^2) (DSDL comment).
  BoundedArray<float, kMaxCovarianceLength> covariance{};

  friend constexpr bool operator==(const RawImu&, const RawImu&) = default;
};

[[nodiscard]] EncodeResult encode(const RawImu& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, RawImu& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
