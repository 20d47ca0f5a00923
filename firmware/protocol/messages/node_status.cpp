#include "firmware/protocol/messages/node_status.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

void write_fields(BitWriter& writer, const NodeStatus& message) noexcept {
  writer.write_unsigned(message.uptime_sec, 32U);
  writer.write_unsigned(message.health, 2U);
  writer.write_unsigned(message.mode, 3U);
  writer.write_unsigned(message.sub_mode, 3U);
  writer.write_unsigned(message.vendor_specific_status_code, 16U);
}

void read_fields(BitReader& reader, NodeStatus& message) noexcept {
  message.uptime_sec = static_cast<std::uint32_t>(reader.read_unsigned(32U));
  message.health = static_cast<std::uint8_t>(reader.read_unsigned(2U));
  message.mode = static_cast<std::uint8_t>(reader.read_unsigned(3U));
  message.sub_mode = static_cast<std::uint8_t>(reader.read_unsigned(3U));
  message.vendor_specific_status_code = static_cast<std::uint16_t>(reader.read_unsigned(16U));
}

EncodeResult encode(const NodeStatus& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) { write_fields(writer, message); });
}

CodecError decode(std::span<const std::uint8_t> payload, NodeStatus& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out,
                                [](BitReader& reader, NodeStatus& message) { read_fields(reader, message); });
}

}  // namespace windhover::dronecan
