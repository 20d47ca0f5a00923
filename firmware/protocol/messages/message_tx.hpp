// Serialise a message and split it into frames in one call, with the payload buffer sized at
// compile time from the type's kMaxPayloadBytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/transfer.hpp"
#include "hal/can_frame.hpp"

namespace windhover::dronecan {

/// Addressing of one outgoing transfer (destination only for service transfers).
struct TxHeader {
  std::uint8_t priority{0};
  std::uint8_t source_node_id{0};
  std::uint8_t destination_node_id{0};
  std::uint8_t transfer_id{0};
};

/// Frames the largest `Message` needs: size an output array with it.
template <typename Message>
[[nodiscard]] constexpr std::size_t max_frame_count_of() noexcept {
  return frame_count_for_payload(Message::kMaxPayloadBytes);
}

/// encode(message) then make_frames(); kEncodeFailed if the message does not serialise. On FD the
/// message is encoded without tail array optimisation (docs/canfd.md).
template <typename Message>
[[nodiscard]] TxResult make_message_frames(const Message& message, const TxHeader& header,
                                           std::span<hal::CanFrame> frames,
                                           FrameFormat format = FrameFormat::kClassic) noexcept {
  std::array<std::uint8_t, (Message::kMaxPayloadBytes > 0U ? Message::kMaxPayloadBytes : 1U)> payload{};
  const EncodeResult encoded = encode(message, std::span<std::uint8_t>(payload), tail_arrays_for(format));
  if (!encoded.ok()) {
    return {TxError::kEncodeFailed, 0U};
  }
  TxTransfer transfer;
  transfer.kind = Message::kKind;
  transfer.data_type_id = Message::kDataTypeId;
  transfer.data_type_signature = Message::kSignature;
  transfer.priority = header.priority;
  transfer.source_node_id = header.source_node_id;
  transfer.destination_node_id = header.destination_node_id;
  transfer.transfer_id = header.transfer_id;
  transfer.payload = std::span<const std::uint8_t>(payload.data(), encoded.payload_bytes);
  transfer.format = format;
  return make_frames(transfer, frames);
}

}  // namespace windhover::dronecan
