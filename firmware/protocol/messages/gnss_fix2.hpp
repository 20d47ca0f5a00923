// uavcan.equipment.gnss.Fix2 (DTID 1063): GNSS navigation solution (LLA, NED velocity, fix status,
// covariance) with an optional ECEF solution, and its nested type ECEFPositionVelocity.
// Layout (firmware/protocol/dsdl/uavcan/equipment/gnss/1063.Fix2.uavcan):
//   uavcan.Timestamp timestamp                       @0    truncated uint56 usec
//   uavcan.Timestamp gnss_timestamp                  @56   truncated uint56 usec
//   uint3 gnss_time_standard                         @112
//   void13                                           @115
//   uint8 num_leap_seconds                           @128
//   int37 longitude_deg_1e8                          @136
//   int37 latitude_deg_1e8                           @173
//   int27 height_ellipsoid_mm                        @210
//   int27 height_msl_mm                              @237
//   float32[3] ned_velocity                          @264  m/s
//   uint6 sats_used                                  @360
//   uint2 status                                     @366
//   uint4 mode                                       @368
//   uint6 sub_mode                                   @372
//   float16[<=36] covariance                         @378  6-bit length prefix (not the last field),
//                                                          then 16 bits per entry
//   float16 pdop                                     @384 + 16 * covariance count
//   ECEFPositionVelocity[<=1] ecef_position_velocity @400 + 16 * covariance count, tail-optimised
//                                                          (last field): no length prefix, present
//                                                          when the payload goes on
// ECEFPositionVelocity (firmware/protocol/dsdl/uavcan/equipment/gnss/ECEFPositionVelocity.uavcan),
// offsets within the element:
//   float32[3] velocity_xyz @0 (m/s), int36[3] position_xyz_mm @96, void6 @204,
//   float16[<=36] covariance @210 with its 6-bit length prefix: inside an element of a
//   tail-optimised array nothing is tail-optimised. 216 bits = 27 bytes without covariance.
// Without covariance and ECEF: 400 bits = 50 bytes, 8 frames. With both covariances full and the
// ECEF element: 1768 bits = 221 bytes, 32 frames. The DSDL's max bits (1769) count the 1-bit
// prefix of ecef_position_velocity that TAO leaves out; kMaxPayloadBytes = ceil(1769 / 8).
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

struct EcefPositionVelocity {
  static constexpr std::uint64_t kSignature = 0x24A5DA4ABEE3A248ULL;  // nested type, dsdl_signature_test
  static constexpr std::string_view kName = "uavcan.equipment.gnss.ECEFPositionVelocity";
  static constexpr std::size_t kMaxCovarianceLength = 36U;

  std::array<float, 3> velocity_xyz{};            // m/s, ECEF x, y, z
  std::array<std::int64_t, 3> position_xyz_mm{};  // int36, mm, ECEF x, y, z (saturates at +-2^35 - 1)
  // Position and velocity covariance in ECEF: m^2, (m/s)^2 and m^2/s (DSDL comment).
  BoundedArray<float, kMaxCovarianceLength> covariance{};

  friend constexpr bool operator==(const EcefPositionVelocity&, const EcefPositionVelocity&) = default;
};

struct GnssFix2 {
  static constexpr std::uint16_t kDataTypeId = 1063U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0xCA41E7000F37435FULL;  // pinned by dsdl_signature_test
  static constexpr std::size_t kMaxPayloadBytes = 222U;               // ceil(1769 / 8)
  static constexpr std::size_t kMinPayloadBytes = 50U;                // no covariance, no ECEF
  static constexpr std::string_view kName = "uavcan.equipment.gnss.Fix2";
  static constexpr std::size_t kMaxCovarianceLength = 36U;
  static constexpr std::uint64_t kTimestampUnknown = 0U;

  static constexpr std::uint8_t kGnssTimeStandardNone = 0U;  // time is unknown
  static constexpr std::uint8_t kGnssTimeStandardTai = 1U;
  static constexpr std::uint8_t kGnssTimeStandardUtc = 2U;
  static constexpr std::uint8_t kGnssTimeStandardGps = 3U;
  static constexpr std::uint8_t kNumLeapSecondsUnknown = 0U;
  static constexpr std::uint8_t kStatusNoFix = 0U;
  static constexpr std::uint8_t kStatusTimeOnly = 1U;
  static constexpr std::uint8_t kStatus2dFix = 2U;
  static constexpr std::uint8_t kStatus3dFix = 3U;
  static constexpr std::uint8_t kModeSingle = 0U;
  static constexpr std::uint8_t kModeDgps = 1U;
  static constexpr std::uint8_t kModeRtk = 2U;
  static constexpr std::uint8_t kModePpp = 3U;
  static constexpr std::uint8_t kSubModeDgpsOther = 0U;
  static constexpr std::uint8_t kSubModeDgpsSbas = 1U;
  static constexpr std::uint8_t kSubModeRtkFloat = 0U;
  static constexpr std::uint8_t kSubModeRtkFixed = 1U;

  std::uint64_t timestamp_usec{kTimestampUnknown};         // uint56, truncated; network time, 0 if none
  std::uint64_t gnss_timestamp_usec{kTimestampUnknown};    // uint56, truncated; in gnss_time_standard
  std::uint8_t gnss_time_standard{kGnssTimeStandardNone};  // uint3
  std::uint8_t num_leap_seconds{kNumLeapSecondsUnknown};   // uint8, UTC leap seconds since 1972
  std::int64_t longitude_deg_1e8{0};                       // int37, degrees * 1e8 (~1 mm per LSB)
  std::int64_t latitude_deg_1e8{0};                        // int37, degrees * 1e8
  std::int32_t height_ellipsoid_mm{0};                     // int27, mm above the ellipsoid
  std::int32_t height_msl_mm{0};                           // int27, mm above mean sea level
  std::array<float, 3> ned_velocity{};                     // m/s, float32, north, east, down
  std::uint8_t sats_used{0};                               // uint6
  std::uint8_t status{kStatusNoFix};                       // uint2
  std::uint8_t mode{kModeSingle};                          // uint4
  std::uint8_t sub_mode{0};                                // uint6
  // Position and velocity covariance: m^2, (m/s)^2 and m^2/s (DSDL comment).
  BoundedArray<float, kMaxCovarianceLength> covariance{};
  float pdop{0.0F};                                                // float16
  BoundedArray<EcefPositionVelocity, 1> ecef_position_velocity{};  // ECEF solution, if available

  friend constexpr bool operator==(const GnssFix2&, const GnssFix2&) = default;
};

void write_fields(BitWriter& writer, const EcefPositionVelocity& ecef) noexcept;
void read_fields(BitReader& reader, EcefPositionVelocity& ecef) noexcept;

[[nodiscard]] EncodeResult encode(const GnssFix2& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, GnssFix2& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
