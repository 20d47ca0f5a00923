#include "firmware/protocol/messages/esc_status.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const EscStatus& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(message.error_count, 32U);
    writer.write_float16(message.voltage);
    writer.write_float16(message.current);
    writer.write_float16(message.temperature);
    writer.write_signed(message.rpm, 18U);
    writer.write_unsigned(message.power_rating_pct, 7U);
    writer.write_unsigned(message.esc_index, 5U);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, EscStatus& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, EscStatus& message) {
    message.error_count = static_cast<std::uint32_t>(reader.read_unsigned(32U));
    message.voltage = reader.read_float16();
    message.current = reader.read_float16();
    message.temperature = reader.read_float16();
    message.rpm = static_cast<std::int32_t>(reader.read_signed(18U));
    message.power_rating_pct = static_cast<std::uint8_t>(reader.read_unsigned(7U));
    message.esc_index = static_cast<std::uint8_t>(reader.read_unsigned(5U));
  });
}

}  // namespace windhover::dronecan
