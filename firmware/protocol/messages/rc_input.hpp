// dronecan.sensors.rc.RCInput (DTID 1140): RC channels and link statistics from a receiver node
// (firmware/protocol/dsdl/dronecan/sensors/rc/1140.RCInput.uavcan; docs/dronecan.md).
//   uint16 status         @0   bits: STATUS_QUALITY_VALID 1, STATUS_FAILSAFE 2, and the 3-bit
//                              STATUS_QUALITY_TYPE field (mask 28) saying what `quality` holds
//   uint8 quality         @16
//   uint4 id              @24  which RC input device
//   uint12[<=32] rcin     @28  channel values 0..4095 (PWM microseconds, 1500 = centre),
//                              tail-optimised (last field): no prefix, count = (payload bits - 28) / 12
// Sizes (docs/dronecan.md): 28 + 12 n bits; 8 channels 16 B (3 frames), 16 channels 28 B (5 frames),
// 32 channels 52 B (8 frames). docs/dronecan.md's max bits (418) count the 6-bit prefix TAO leaves out:
// kMaxPayloadBytes = ceil(418 / 8) = 53, which would hold a 33rd channel: kArrayTooLong.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/bounded_array.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct RcInput {
  static constexpr std::uint16_t kDataTypeId = 1140U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0x771555E596AAB4CFULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 53U;                // ceil(418 / 8)
  static constexpr std::size_t kMinPayloadBytes = 4U;                 // 28 bits, no channel
  static constexpr std::string_view kName = "dronecan.sensors.rc.RCInput";
  static constexpr std::size_t kMaxChannels = 32U;
  static constexpr unsigned kIdBits = 4U;
  static constexpr unsigned kChannelBits = 12U;
  static constexpr std::uint16_t kMaxChannelValue = 4095U;

  static constexpr std::uint16_t kStatusQualityValid = 1U;         // quality is valid
  static constexpr std::uint16_t kStatusFailsafe = 2U;             // the receiver lost the transmitter
  static constexpr std::uint16_t kStatusQualityType = 28U;         // mask of the quality type (below)
  static constexpr std::uint8_t kQualityTypeRssi = 0U;             // RSSI, 0 none .. 255 full
  static constexpr std::uint8_t kQualityTypeLqActiveAntenna = 4U;  // LQ % in bits 1-7, antenna in bit 8
  static constexpr std::uint8_t kQualityTypeRssiDbm = 8U;          // inverted dBm: 1 = -1 dBm
  static constexpr std::uint8_t kQualityTypeSnr = 12U;             // device units, shifted by 128
  static constexpr std::uint8_t kQualityTypeTxPower = 16U;         // uplink power, 5 mW units

  std::uint16_t status{0};
  std::uint8_t quality{0};
  std::uint8_t id{0};                                // uint4 (saturated on encode)
  BoundedArray<std::uint16_t, kMaxChannels> rcin{};  // uint12 each (saturated on encode)

  [[nodiscard]] constexpr bool failsafe() const noexcept { return (status & kStatusFailsafe) != 0U; }
  [[nodiscard]] constexpr bool quality_valid() const noexcept { return (status & kStatusQualityValid) != 0U; }
  /// One of the kQualityType* values (the status bits under kStatusQualityType).
  [[nodiscard]] constexpr std::uint8_t quality_type() const noexcept {
    return static_cast<std::uint8_t>(status & kStatusQualityType);
  }

  friend constexpr bool operator==(const RcInput&, const RcInput&) = default;
};

[[nodiscard]] EncodeResult encode(const RcInput& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
/// Surplus bits below one 12-bit channel are padding; more than 32 channels is kArrayTooLong.
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, RcInput& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
