// uavcan.equipment.air_data.StaticTemperature (DTID 1029), 32 bits = 4 bytes, always one frame
// (firmware/protocol/dsdl/uavcan/equipment/air_data/1029.StaticTemperature.uavcan):
//   float16 static_temperature @0 (K), float16 static_temperature_variance @16 (K^2).
// float16 near 300 K has a resolution of 0.25 K (313.15 K goes out as 313.25 K).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct StaticTemperature {
  static constexpr std::uint16_t kDataTypeId = 1029U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0x49272A6477D96271ULL;  // pinned by dsdl_signature_test
  static constexpr std::size_t kMaxPayloadBytes = 4U;                 // 32 bits
  static constexpr std::size_t kMinPayloadBytes = 4U;
  static constexpr std::string_view kName = "uavcan.equipment.air_data.StaticTemperature";

  float static_temperature{0.0F};           // K, float16
  float static_temperature_variance{0.0F};  // K^2, float16

  friend constexpr bool operator==(const StaticTemperature&, const StaticTemperature&) = default;
};

[[nodiscard]] EncodeResult encode(const StaticTemperature& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, StaticTemperature& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
