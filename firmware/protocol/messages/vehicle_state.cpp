#include "firmware/protocol/messages/vehicle_state.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const VehicleState& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(message.sequence, 32U);
    for (float v : message.position_m) writer.write_float32(v);
    for (float v : message.velocity_m_s) writer.write_float32(v);
    for (float v : message.attitude_rad) writer.write_float32(v);
    for (float v : message.body_rate_rad_s) writer.write_float16(v);
    writer.write_unsigned(message.flags, 8U);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, VehicleState& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, VehicleState& message) {
    message.sequence = static_cast<std::uint32_t>(reader.read_unsigned(32U));
    for (float& v : message.position_m) v = reader.read_float32();
    for (float& v : message.velocity_m_s) v = reader.read_float32();
    for (float& v : message.attitude_rad) v = reader.read_float32();
    for (float& v : message.body_rate_rad_s) v = reader.read_float16();
    message.flags = static_cast<std::uint8_t>(reader.read_unsigned(8U));
  });
}

}  // namespace windhover::dronecan
