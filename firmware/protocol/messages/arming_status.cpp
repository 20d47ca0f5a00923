#include "firmware/protocol/messages/arming_status.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const ArmingStatus& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays,
                                [&](BitWriter& writer) { writer.write_unsigned(message.status, 8U); });
}

CodecError decode(std::span<const std::uint8_t> payload, ArmingStatus& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, ArmingStatus& message) {
    message.status = static_cast<std::uint8_t>(reader.read_unsigned(8U));
  });
}

}  // namespace windhover::dronecan
