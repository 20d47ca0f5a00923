// Chip-independent parts of the FDCAN driver, pure functions the host tests check:
//   * nominal bit timing for classic CAN from the kernel clock (RM0433 56.4.6 "Bit timing"),
//   * the message RAM layout of one FDCAN instance (RM0433 56.4.11, figure 686),
//   * filter elements (RM0433 56.4.20 standard, 56.4.21 extended),
//   * Tx/Rx element words for a CAN frame (RM0433 56.4.18 Rx, 56.4.19 Tx).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "boards/stm32h743/registers/fdcan.hpp"
#include "hal/can_frame.hpp"

namespace windhover::boards::stm32h743 {

// One bit = 1 (sync) + tseg1 + tseg2 time quanta of prescaler / kernel clock each.
struct NominalBitTiming {
  std::uint32_t prescaler{1};  // 1..512
  std::uint32_t tseg1_tq{1};   // 2..256 (propagation + phase 1)
  std::uint32_t tseg2_tq{1};   // 2..128 (phase 2)
  std::uint32_t sjw_tq{1};     // 1..128, <= tseg2

  [[nodiscard]] constexpr std::uint32_t tq_per_bit() const { return 1U + tseg1_tq + tseg2_tq; }
  // Sample point in per mille of the bit.
  [[nodiscard]] constexpr std::uint32_t sample_point_permille() const {
    return (1000U * (1U + tseg1_tq) + tq_per_bit() / 2U) / tq_per_bit();
  }
  [[nodiscard]] constexpr std::uint32_t nbtp() const {
    return fdcan::kNbtpNsjw(sjw_tq - 1U) | fdcan::kNbtpNbrp(prescaler - 1U) | fdcan::kNbtpNtseg1(tseg1_tq - 1U) |
           fdcan::kNbtpNtseg2(tseg2_tq - 1U);
  }
};

// The exact timing for `bitrate` from `kernel_hz` with the sample point closest to the target
// (DroneCAN / CiA 301: 87.5 %), using the smallest prescaler that fits (most quanta per bit, the
// finest placement of the sample point); SJW = phase 2 (the widest resynchronization). nullopt
// when no prescaler divides the kernel clock into a whole number of quanta per bit in 8..385.
[[nodiscard]] constexpr std::optional<NominalBitTiming> nominal_bit_timing(std::uint32_t kernel_hz,
                                                                           std::uint32_t bitrate,
                                                                           std::uint32_t sample_point_permille = 875U) {
  if (bitrate == 0U || kernel_hz == 0U) {
    return std::nullopt;
  }
  for (std::uint32_t prescaler = 1U; prescaler <= 512U; ++prescaler) {
    const std::uint64_t per_bit = static_cast<std::uint64_t>(prescaler) * bitrate;
    if (kernel_hz % per_bit != 0U) {
      continue;
    }
    const auto tq = static_cast<std::uint32_t>(kernel_hz / per_bit);
    if (tq > 385U) {
      continue;  // 1 + 256 + 128
    }
    if (tq < 8U) {
      return std::nullopt;  // larger prescalers only make fewer quanta
    }
    // tseg2 = round(tq * (1 - sp)), at least 2 quanta (ISO 11898-1: phase segment 2 >= the
    // information processing time of 2 quanta).
    std::uint32_t tseg2 = (tq * (1000U - sample_point_permille) + 500U) / 1000U;
    tseg2 = tseg2 < 2U ? 2U : tseg2;
    tseg2 = tseg2 > 128U ? 128U : tseg2;
    const std::uint32_t tseg1 = tq - 1U - tseg2;
    if (tseg1 < 2U || tseg1 > 256U) {
      continue;
    }
    return NominalBitTiming{prescaler, tseg1, tseg2, tseg2};
  }
  return std::nullopt;
}

// Words of each element with 8-byte data fields (RXESC/TXESC = 0): 2 header words + 2 data words.
inline constexpr std::uint32_t kRxElementWords = 4U;
inline constexpr std::uint32_t kTxElementWords = 4U;
inline constexpr std::uint32_t kExtendedFilterWords = 2U;
inline constexpr std::uint32_t kStandardFilterWords = 1U;

struct MessageRamRequest {
  std::uint32_t base_word{0};          // where this instance's part starts (FDCAN2 after FDCAN1's)
  std::uint32_t standard_filters{0};   // 0..128
  std::uint32_t extended_filters{0};   // 0..64
  std::uint32_t rx_fifo0_elements{0};  // 0..64
  std::uint32_t tx_fifo_elements{0};   // 0..32
};

struct MessageRamLayout {
  bool ok{false};
  std::uint32_t standard_filter_word{0};
  std::uint32_t extended_filter_word{0};
  std::uint32_t rx_fifo0_word{0};
  std::uint32_t tx_buffer_word{0};
  std::uint32_t end_word{0};  // first word after this instance's part
};

// Sections one after the other, in the order of RM0433 figure 686 (filters, Rx FIFO 0, Tx buffers;
// no Rx FIFO 1, no Rx buffers, no Tx event FIFO), checked against the 2560 words of the RAM.
[[nodiscard]] constexpr MessageRamLayout layout_message_ram(const MessageRamRequest& r) {
  MessageRamLayout l;
  if (r.standard_filters > 128U || r.extended_filters > 64U || r.rx_fifo0_elements > 64U || r.tx_fifo_elements > 32U) {
    return l;
  }
  l.standard_filter_word = r.base_word;
  l.extended_filter_word = l.standard_filter_word + r.standard_filters * kStandardFilterWords;
  l.rx_fifo0_word = l.extended_filter_word + r.extended_filters * kExtendedFilterWords;
  l.tx_buffer_word = l.rx_fifo0_word + r.rx_fifo0_elements * kRxElementWords;
  l.end_word = l.tx_buffer_word + r.tx_fifo_elements * kTxElementWords;
  l.ok = l.end_word <= kFdcanMessageRamWords;
  return l;
}

// An extended-identifier acceptance filter: classic id/mask, matching frames go to Rx FIFO 0.
struct ExtendedFilter {
  std::uint32_t id{0};
  std::uint32_t mask{0};  // 1 = this bit must equal id's
};

[[nodiscard]] constexpr std::array<std::uint32_t, 2> extended_filter_element(const ExtendedFilter& f) {
  return {fdcan::kXfeF0Efec(fdcan::kFilterConfigFifo0) | fdcan::kXfeF0Efid1(f.id),
          fdcan::kXfeF1Eft(fdcan::kFilterTypeClassic) | fdcan::kXfeF1Efid2(f.mask)};
}

// DroneCAN (UAVCAN v0 spec 4.2.1): a message frame's identifier carries the data type id in bits
// 23:8 and 0 in bit 7 (service flag); this filter accepts one message type from any node.
[[nodiscard]] constexpr ExtendedFilter dronecan_message_filter(std::uint16_t data_type_id) {
  return {static_cast<std::uint32_t>(data_type_id) << 8, (0xFFFFU << 8) | (1U << 7)};
}
// Service frames (bit 7 = 1) addressed to `node_id` (destination in bits 14:8), any type.
[[nodiscard]] constexpr ExtendedFilter dronecan_service_filter(std::uint8_t node_id) {
  return {(static_cast<std::uint32_t>(node_id) << 8) | (1U << 7), (0x7FU << 8) | (1U << 7)};
}

// The header and data words of a Tx element for a classic frame (FDF = 0, BRS = 0, no event).
struct ElementWords {
  std::array<std::uint32_t, 4> words{};
};

[[nodiscard]] constexpr ElementWords tx_element(const hal::CanFrame& frame) {
  ElementWords e;
  e.words[0] =
      frame.extended ? (fdcan::kElementXtd | fdcan::kElementExtendedId(frame.id)) : fdcan::kElementStandardId(frame.id);
  e.words[1] = fdcan::kTxT1Dlc(frame.dlc);
  for (std::size_t i = 0; i < hal::kClassicMaxDataBytes; ++i) {
    e.words[2 + i / 4] |= static_cast<std::uint32_t>(frame.data[i]) << (8U * (i % 4U));  // byte 0 lowest
  }
  return e;
}

enum class RxElementKind : std::uint8_t { kClassic, kRemote, kFd };

// A received element as a frame; kRemote and kFd elements are not frames the HAL moves.
[[nodiscard]] constexpr RxElementKind rx_frame(const std::array<std::uint32_t, 4>& words, hal::CanFrame& out) {
  const std::uint32_t r0 = words[0];
  const std::uint32_t r1 = words[1];
  if ((r1 & fdcan::kRxR1Fdf) != 0U) {
    return RxElementKind::kFd;
  }
  if ((r0 & fdcan::kElementRtr) != 0U) {
    return RxElementKind::kRemote;
  }
  out.extended = (r0 & fdcan::kElementXtd) != 0U;
  out.id = out.extended ? fdcan::kElementExtendedId.get(r0) : fdcan::kElementStandardId.get(r0);
  const std::uint32_t dlc = fdcan::kRxR1Dlc.get(r1);
  out.dlc = static_cast<std::uint8_t>(dlc > 8U ? 8U : dlc);  // classic CAN: DLC 9..15 mean 8 bytes
  for (std::size_t i = 0; i < hal::kClassicMaxDataBytes; ++i) {
    out.data[i] = i < out.dlc ? static_cast<std::uint8_t>(words[2 + i / 4] >> (8U * (i % 4U))) : std::uint8_t{0};
  }
  return RxElementKind::kClassic;
}

}  // namespace windhover::boards::stm32h743
