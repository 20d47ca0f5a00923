#include "firmware/protocol/messages/static_pressure.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const StaticPressure& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_float32(message.static_pressure);
    writer.write_float16(message.static_pressure_variance);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, StaticPressure& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, StaticPressure& message) {
    message.static_pressure = reader.read_float32();
    message.static_pressure_variance = reader.read_float16();
  });
}

}  // namespace windhover::dronecan
