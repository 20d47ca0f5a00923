// A classic CAN 2.0B frame, the unit the HAL's CAN contract moves. Plain data, no dependencies,
// so that the DroneCAN library in firmware/protocol can use it without seeing any HAL.
#pragma once

#include <array>
#include <cstdint>

namespace windhover::hal {

struct CanFrame {
  static constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFU;  // 29-bit identifier
  static constexpr std::uint8_t kMaxDataBytes = 8U;

  std::uint32_t id{0};  // 29-bit identifier when `extended`, else 11-bit
  bool extended{true};  // DroneCAN uses extended identifiers only
  std::uint8_t dlc{0};  // 0..8 data bytes
  std::array<std::uint8_t, kMaxDataBytes> data{};
  std::uint64_t timestamp_us{0};  // receive time (monotonic), 0 when unknown
};

}  // namespace windhover::hal
