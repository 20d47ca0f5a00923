#include "firmware/protocol/messages/rc_input.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const RcInput& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(message.status, 16U);
    writer.write_unsigned(message.quality, 8U);
    writer.write_unsigned(message.id, RcInput::kIdBits);
    detail::write_dynamic_array(
        writer, message.rcin, detail::ArrayLayout::kTailOptimized,
        [](BitWriter& w, std::uint16_t value) { w.write_unsigned(value, RcInput::kChannelBits); });
  });
}

CodecError decode(std::span<const std::uint8_t> payload, RcInput& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, RcInput& message) {
    message.status = static_cast<std::uint16_t>(reader.read_unsigned(16U));
    message.quality = static_cast<std::uint8_t>(reader.read_unsigned(8U));
    message.id = static_cast<std::uint8_t>(reader.read_unsigned(RcInput::kIdBits));
    detail::read_dynamic_array(
        reader, message.rcin, detail::ArrayLayout::kTailOptimized, RcInput::kChannelBits,
        [](BitReader& r) { return static_cast<std::uint16_t>(r.read_unsigned(RcInput::kChannelBits)); });
  });
}

}  // namespace windhover::dronecan
