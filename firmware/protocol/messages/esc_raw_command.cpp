#include "firmware/protocol/messages/esc_raw_command.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const EscRawCommand& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    detail::write_dynamic_array(
        writer, message.cmd, detail::ArrayLayout::kTailOptimized,
        [](BitWriter& w, std::int16_t command) { w.write_signed(command, EscRawCommand::kCommandBits); });
  });
}

CodecError decode(std::span<const std::uint8_t> payload, EscRawCommand& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, EscRawCommand& message) {
    detail::read_dynamic_array(
        reader, message.cmd, detail::ArrayLayout::kTailOptimized, EscRawCommand::kCommandBits,
        [](BitReader& r) { return static_cast<std::int16_t>(r.read_signed(EscRawCommand::kCommandBits)); });
  });
}

}  // namespace windhover::dronecan
