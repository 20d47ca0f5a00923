// DroneCAN transfer layer, transmit side (UAVCAN v0 spec section 4.2 "Transfer layer";
// docs/dronecan.md "Tail byte", "Transfer CRC").
//
//  * Every frame ends with a tail byte: bit 7 start of transfer, bit 6 end of transfer, bit 5
//    toggle (0 in the first frame, then alternating), bits 4..0 the transfer id.
//  * A payload of at most 7 bytes goes in one frame with no CRC.
//  * A longer payload is split over ceil((payload + 2) / 7) frames; the first two bytes are the
//    transfer CRC (CRC-16-CCITT-FALSE seeded with the signature, then run over the payload),
//    little-endian, so frame 0 carries CRC + 5 payload bytes. All frames but the last are full.
//  * On CAN FD (docs/canfd.md "Wire rules", as libcanard's v0 FD support sends it): a frame holds
//    63 bytes + tail byte, so a payload of at most 63 bytes is one frame and a longer one takes
//    ceil((payload + 2) / 63) frames of 64 bytes but the last. A frame whose length is not a valid
//    FD length (0..8, 12, 16, 20, 24, 32, 48, 64) is padded with zero bytes placed before the tail
//    byte, and the transfer CRC of a multi-frame transfer runs over the last frame's padding too.
//    Tail array optimisation is off on FD (message codecs take TailArrays::kPrefixed).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/can_id.hpp"
#include "hal/can_frame.hpp"

namespace windhover::dronecan {

inline constexpr std::size_t kFramePayloadBytes = 7U;     // classic CAN: 8 data bytes - tail byte
inline constexpr std::size_t kFdFramePayloadBytes = 63U;  // CAN FD: 64 data bytes - tail byte
inline constexpr std::uint8_t kTransferIdMask = 0x1FU;    // 5-bit transfer id, wraps 31 -> 0
inline constexpr std::size_t kTransferCrcBytes = 2U;

/// The fields of a tail byte.
struct TailByte {
  bool start_of_transfer{false};
  bool end_of_transfer{false};
  bool toggle{false};
  std::uint8_t transfer_id{0};  // 0..31

  [[nodiscard]] constexpr std::uint8_t encode() const noexcept {
    return static_cast<std::uint8_t>((start_of_transfer ? 0x80U : 0U) | (end_of_transfer ? 0x40U : 0U) |
                                     (toggle ? 0x20U : 0U) | (transfer_id & kTransferIdMask));
  }
  [[nodiscard]] static constexpr TailByte decode(std::uint8_t tail) noexcept {
    return TailByte{(tail & 0x80U) != 0U, (tail & 0x40U) != 0U, (tail & 0x20U) != 0U,
                    static_cast<std::uint8_t>(tail & kTransferIdMask)};
  }
  friend constexpr bool operator==(const TailByte&, const TailByte&) = default;
};

/// The transfer id after `transfer_id` (mod 32).
[[nodiscard]] constexpr std::uint8_t next_transfer_id(std::uint8_t transfer_id) noexcept {
  return static_cast<std::uint8_t>((transfer_id + 1U) & kTransferIdMask);
}

/// Classic CAN or CAN FD frames: chosen per interface (docs/canfd.md).
enum class FrameFormat : std::uint8_t { kClassic, kFd };

/// Payload bytes one frame of `format` carries besides its tail byte.
[[nodiscard]] constexpr std::size_t frame_payload_bytes(FrameFormat format) noexcept {
  return format == FrameFormat::kFd ? kFdFramePayloadBytes : kFramePayloadBytes;
}

/// Whether message codecs tail-optimise on `format` (classic only, docs/dronecan.md "TAO").
[[nodiscard]] constexpr TailArrays tail_arrays_for(FrameFormat format) noexcept {
  return format == FrameFormat::kFd ? TailArrays::kPrefixed : TailArrays::kOptimised;
}

/// Number of frames a payload of `payload_bytes` takes (docs/dronecan.md "Frame counts" for
/// classic CAN; docs/canfd.md for FD).
[[nodiscard]] constexpr std::size_t frame_count_for_payload(std::size_t payload_bytes,
                                                            FrameFormat format = FrameFormat::kClassic) noexcept {
  const std::size_t per_frame = frame_payload_bytes(format);
  if (payload_bytes <= per_frame) {
    return 1U;
  }
  return (payload_bytes + kTransferCrcBytes + per_frame - 1U) / per_frame;
}

/// One transfer to send. For anonymous messages set `source_node_id` to 0 and fill
/// `discriminator`; for service transfers `destination_node_id` must be 1..127.
struct TxTransfer {
  TransferKind kind{TransferKind::kMessage};
  std::uint16_t data_type_id{0};
  std::uint64_t data_type_signature{0};  // seeds the CRC of multi-frame transfers
  std::uint8_t priority{0};
  std::uint8_t source_node_id{0};
  std::uint8_t destination_node_id{0};
  std::uint16_t discriminator{0};  // anonymous messages only
  std::uint8_t transfer_id{0};     // 0..31
  std::span<const std::uint8_t> payload{};
  FrameFormat format{FrameFormat::kClassic};
};

enum class TxError : std::uint8_t {
  kNone = 0,
  kInvalidCanId,         // priority, data type id or a node id out of range
  kInvalidTransferId,    // transfer id above 31
  kAnonymousMultiFrame,  // anonymous transfers must fit one frame (spec 4.2.1)
  kOutputTooSmall,       // fewer output frames than frame_count_for_payload()
  kEncodeFailed,         // make_message_frames(): the message did not serialise
  kFdNotSupported        // an FD transfer on a build whose frames hold 8 bytes (hal/can_frame.hpp)
};

struct TxResult {
  TxError error{TxError::kNone};
  std::size_t frame_count{0U};  // frames written to the output (0 on error)
  [[nodiscard]] constexpr bool ok() const noexcept { return error == TxError::kNone; }
};

/// Splits `transfer` into frames written to `frames[0 .. frame_count)`. The frames'
/// `timestamp_us` is 0; nothing is written on error.
[[nodiscard]] TxResult make_frames(const TxTransfer& transfer, std::span<hal::CanFrame> frames) noexcept;

/// Transmit-side transfer id bookkeeping: one counter per (data type, kind, destination), the
/// session key of spec 4.2.3 seen from the sender (our own source id is fixed). Responses do not
/// use it: a response repeats the transfer id of the request it answers.
template <std::size_t kCapacity>
class TransferIdCounters {
 public:
  static_assert(kCapacity > 0U);

  /// The transfer id to use for the next transfer of this key; the stored counter advances
  /// (31 wraps to 0). nullopt when the key is new and all kCapacity slots are taken.
  [[nodiscard]] std::optional<std::uint8_t> take(std::uint16_t data_type_id, TransferKind kind,
                                                 std::uint8_t destination_node_id) noexcept {
    for (std::size_t i = 0; i < used_; ++i) {
      Entry& entry = entries_[i];
      if (entry.data_type_id == data_type_id && entry.kind == kind &&
          entry.destination_node_id == destination_node_id) {
        const std::uint8_t current = entry.next_transfer_id;
        entry.next_transfer_id = next_transfer_id(current);
        return current;
      }
    }
    if (used_ == kCapacity) {
      return std::nullopt;
    }
    entries_[used_] = Entry{data_type_id, kind, destination_node_id, next_transfer_id(0U)};
    ++used_;
    return std::uint8_t{0U};
  }

  [[nodiscard]] std::size_t size() const noexcept { return used_; }

 private:
  struct Entry {
    std::uint16_t data_type_id{0};
    TransferKind kind{TransferKind::kMessage};
    std::uint8_t destination_node_id{0};
    std::uint8_t next_transfer_id{0};
  };
  std::array<Entry, kCapacity> entries_{};
  std::size_t used_{0U};
};

}  // namespace windhover::dronecan
