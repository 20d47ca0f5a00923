// uavcan.equipment.air_data.StaticPressure (DTID 1028), 48 bits = 6 bytes, always one frame
// (firmware/protocol/dsdl/uavcan/equipment/air_data/1028.StaticPressure.uavcan):
//   float32 static_pressure @0 (Pa), float16 static_pressure_variance @32 (Pa^2).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct StaticPressure {
  static constexpr std::uint16_t kDataTypeId = 1028U;
  static constexpr TransferKind kKind = TransferKind::kMessage;
  static constexpr std::uint64_t kSignature = 0xCDC7C43412BDC89AULL;  // pinned by dsdl_signature_test
  static constexpr std::size_t kMaxPayloadBytes = 6U;                 // 48 bits
  static constexpr std::size_t kMinPayloadBytes = 6U;
  static constexpr std::string_view kName = "uavcan.equipment.air_data.StaticPressure";

  float static_pressure{0.0F};           // Pa, float32
  float static_pressure_variance{0.0F};  // Pa^2, float16 (saturates at 65504 Pa^2)

  friend constexpr bool operator==(const StaticPressure&, const StaticPressure&) = default;
};

[[nodiscard]] EncodeResult encode(const StaticPressure& message, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, StaticPressure& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
