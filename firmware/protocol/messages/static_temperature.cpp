#include "firmware/protocol/messages/static_temperature.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const StaticTemperature& message, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_float16(message.static_temperature);
    writer.write_float16(message.static_temperature_variance);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, StaticTemperature& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, StaticTemperature& message) {
    message.static_temperature = reader.read_float16();
    message.static_temperature_variance = reader.read_float16();
  });
}

}  // namespace windhover::dronecan
