#include "firmware/protocol/transfer.hpp"

#include <algorithm>

#include "firmware/protocol/crc.hpp"

namespace windhover::dronecan {

namespace {

// The data length of a frame holding `bytes` (payload + tail): itself on classic CAN, the next
// valid FD length on FD.
std::size_t padded_length(std::size_t bytes, FrameFormat format) noexcept {
  return format == FrameFormat::kFd ? hal::fd_length_for(bytes) : bytes;
}

std::uint16_t crc16_add_zeros(std::uint16_t crc, std::size_t count) noexcept {
  for (std::size_t i = 0; i < count; ++i) {
    crc = crc16_add(crc, std::uint8_t{0U});
  }
  return crc;
}

}  // namespace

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
  const bool fd = transfer.format == FrameFormat::kFd;
  if (fd && !hal::kCanFdFrames) {
    return {TxError::kFdNotSupported, 0U};
  }
  const std::span<const std::uint8_t> payload = transfer.payload;
  const std::size_t per_frame = frame_payload_bytes(transfer.format);
  const std::size_t frame_count = frame_count_for_payload(payload.size(), transfer.format);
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
    frame.fd = fd;
    std::copy(payload.begin(), payload.end(), frame.data.begin());
    // FD: zero padding (left by the frame's initialiser) up to a valid length, tail byte last.
    const std::size_t length = padded_length(payload.size() + 1U, transfer.format);
    frame.data[length - 1U] = TailByte{true, true, false, transfer.transfer_id}.encode();
    frame.dlc = static_cast<std::uint8_t>(length);
    return {TxError::kNone, 1U};
  }

  // Multi-frame: the byte stream is CRC (little-endian) followed by the payload, cut into
  // 7-byte (FD: 63-byte) pieces, each followed by a tail byte (spec 4.2.2). On FD the last
  // frame's padding is part of the stream and of the CRC (docs/canfd.md "Wire rules").
  const std::size_t stream_bytes = kTransferCrcBytes + payload.size();
  const std::size_t last_chunk = stream_bytes - (frame_count - 1U) * per_frame;
  const std::size_t padding = padded_length(last_chunk + 1U, transfer.format) - (last_chunk + 1U);
  const std::uint16_t crc = crc16_add_zeros(transfer_crc(transfer.data_type_signature, payload), padding);
  const std::array<std::uint8_t, kTransferCrcBytes> crc_bytes{static_cast<std::uint8_t>(crc & 0xFFU),
                                                              static_cast<std::uint8_t>(crc >> 8U)};
  const auto stream_byte = [&](std::size_t index) {
    return index < kTransferCrcBytes ? crc_bytes[index] : payload[index - kTransferCrcBytes];
  };
  bool toggle = false;
  std::size_t stream_index = 0U;
  for (std::size_t frame_index = 0; frame_index < frame_count; ++frame_index) {
    hal::CanFrame& frame = frames[frame_index];
    frame = hal::CanFrame{};
    frame.id = *can_id;
    frame.fd = fd;
    const std::size_t chunk = std::min(per_frame, stream_bytes - stream_index);
    for (std::size_t i = 0; i < chunk; ++i) {
      frame.data[i] = stream_byte(stream_index + i);
    }
    stream_index += chunk;
    const std::size_t length = padded_length(chunk + 1U, transfer.format);
    frame.data[length - 1U] =
        TailByte{frame_index == 0U, frame_index + 1U == frame_count, toggle, transfer.transfer_id}.encode();
    frame.dlc = static_cast<std::uint8_t>(length);
    toggle = !toggle;
  }
  return {TxError::kNone, frame_count};
}

}  // namespace windhover::dronecan
