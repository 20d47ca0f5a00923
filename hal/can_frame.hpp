// A CAN frame, the unit the HAL's CAN contract moves: classic CAN 2.0B (up to 8 data bytes) or,
// where the build has room for it, CAN FD (up to 64). Plain data, no dependencies, so that the
// DroneCAN library in firmware/protocol can use it without seeing any HAL.
//
// How large a frame is, is a property of the build, not of the frame (docs/canfd.md "Frame
// type"): Linux builds (SocketCAN, the SIL) carry 64 data bytes so that one interface can run
// classic or FD; the microcontroller builds (STM32H743, whose FDCAN runs in classic mode, and the
// MPS2 emulation) keep 8, because their frame queues would grow 8x and the STM32H743 image has a
// 64 KiB RAM budget. Everything that fills a frame checks `kMaxDataBytes`, so an FD frame
// cannot be built where it does not fit.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace windhover::hal {

inline constexpr std::uint8_t kClassicMaxDataBytes = 8U;
inline constexpr std::uint8_t kFdMaxDataBytes = 64U;

#if defined(__linux__)
inline constexpr bool kCanFdFrames = true;
#else
inline constexpr bool kCanFdFrames = false;
#endif

/// The data lengths a CAN FD frame can have (DLC 0..15): 0..8, 12, 16, 20, 24, 32, 48, 64.
[[nodiscard]] constexpr bool is_valid_fd_length(std::size_t length) noexcept {
  return length <= 8U || length == 12U || length == 16U || length == 20U || length == 24U || length == 32U ||
         length == 48U || length == 64U;
}

/// The smallest valid CAN FD data length that holds `length` bytes (`length` <= 64).
[[nodiscard]] constexpr std::size_t fd_length_for(std::size_t length) noexcept {
  constexpr std::array<std::size_t, 7> kLengths{12U, 16U, 20U, 24U, 32U, 48U, 64U};
  if (length <= 8U) {
    return length;
  }
  for (const std::size_t valid : kLengths) {
    if (length <= valid) {
      return valid;
    }
  }
  return kFdMaxDataBytes;
}

/// The valid CAN FD data length just below `length` (a valid length above 8): a frame of
/// `length` bytes was padded from more than this many.
[[nodiscard]] constexpr std::size_t fd_length_below(std::size_t length) noexcept {
  constexpr std::array<std::size_t, 8> kLengths{8U, 12U, 16U, 20U, 24U, 32U, 48U, 64U};
  std::size_t below = 0U;
  for (const std::size_t valid : kLengths) {
    if (valid >= length) {
      break;
    }
    below = valid;
  }
  return below;
}

struct CanFrame {
  static constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFU;  // 29-bit identifier
  static constexpr std::uint8_t kMaxDataBytes = kCanFdFrames ? kFdMaxDataBytes : kClassicMaxDataBytes;

  std::uint32_t id{0};  // 29-bit identifier when `extended`, else 11-bit
  bool extended{true};  // DroneCAN uses extended identifiers only
  bool fd{false};       // a CAN FD frame (FDF): up to 64 data bytes; a classic frame when false
  std::uint8_t dlc{0};  // number of data bytes: 0..8 classic, a valid FD length (0..64) for FD
  std::array<std::uint8_t, kMaxDataBytes> data{};
  std::uint64_t timestamp_us{0};  // receive time (monotonic), 0 when unknown
};

}  // namespace windhover::hal
