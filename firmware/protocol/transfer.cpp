#include "firmware/protocol/transfer.hpp"

#include <algorithm>

#include "firmware/protocol/crc.hpp"

namespace windhover::dronecan {

TxResult make_frames(const TxTransfer& transfer, std::span<hal::CanFrame> frames) noexcept {
  CanId id;
  id.kind = transfer.kind;
  id.priority = transfer.priority;
  id.data_type_id = transfer.data_type_id;
  id.source_node_id = transfer.source_node_id;
  id.destination_node_id = transfer.kind == TransferKind::kMessage ? std::uint8_t{0U} : transfer.destination_node_id;
  id.discriminator = transfer.discriminator;
  const std::optional<std::uint32_t> can_id = make_can_id(id);
  if (!can_id) {
    return {TxError::kInvalidCanId, 0U};
  }
  if (transfer.transfer_id > kTransferIdMask) {
    return {TxError::kInvalidTransferId, 0U};
  }
  const std::span<const std::uint8_t> payload = transfer.payload;
  const std::size_t frame_count = frame_count_for_payload(payload.size());
  if (frame_count > 1U && id.anonymous()) {
    return {TxError::kAnonymousMultiFrame, 0U};
  }
  if (frames.size() < frame_count) {
    return {TxError::kOutputTooSmall, 0U};
  }

  if (frame_count == 1U) {
    hal::CanFrame& frame = frames[0];
    frame = hal::CanFrame{};
    frame.id = *can_id;
    std::copy(payload.begin(), payload.end(), frame.data.begin());
    frame.data[payload.size()] = TailByte{true, true, false, transfer.transfer_id}.encode();
    frame.dlc = static_cast<std::uint8_t>(payload.size() + 1U);
    return {TxError::kNone, 1U};
  }

  // Multi-frame: the byte stream is CRC (little-endian) followed by the payload, cut into
  // 7-byte pieces, each followed by a tail byte (spec 4.2.2).
  const std::uint16_t crc = transfer_crc(transfer.data_type_signature, payload);
  const std::array<std::uint8_t, kTransferCrcBytes> crc_bytes{static_cast<std::uint8_t>(crc & 0xFFU),
                                                              static_cast<std::uint8_t>(crc >> 8U)};
  const std::size_t stream_bytes = kTransferCrcBytes + payload.size();
  const auto stream_byte = [&](std::size_t index) {
    return index < kTransferCrcBytes ? crc_bytes[index] : payload[index - kTransferCrcBytes];
  };
  bool toggle = false;
  std::size_t stream_index = 0U;
  for (std::size_t frame_index = 0; frame_index < frame_count; ++frame_index) {
    hal::CanFrame& frame = frames[frame_index];
    frame = hal::CanFrame{};
    frame.id = *can_id;
    const std::size_t chunk = std::min(kFramePayloadBytes, stream_bytes - stream_index);
    for (std::size_t i = 0; i < chunk; ++i) {
      frame.data[i] = stream_byte(stream_index + i);
    }
    stream_index += chunk;
    frame.data[chunk] =
        TailByte{frame_index == 0U, frame_index + 1U == frame_count, toggle, transfer.transfer_id}.encode();
    frame.dlc = static_cast<std::uint8_t>(chunk + 1U);
    toggle = !toggle;
  }
  return {TxError::kNone, frame_count};
}

}  // namespace windhover::dronecan
