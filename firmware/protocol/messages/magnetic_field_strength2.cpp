#include "firmware/protocol/messages/magnetic_field_strength2.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {
namespace {

constexpr unsigned kFloat16Bits = 16U;

void write_float16(BitWriter& writer, float value) { writer.write_float16(value); }
float read_float16(BitReader& reader) { return reader.read_float16(); }

}  // namespace

EncodeResult encode(const MagneticFieldStrength2& message, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(message.sensor_id, 8U);
    for (const float v : message.magnetic_field_ga) writer.write_float16(v);
    detail::write_dynamic_array(writer, message.magnetic_field_covariance, detail::ArrayLayout::kTailOptimized,
                                write_float16);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, MagneticFieldStrength2& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, MagneticFieldStrength2& message) {
    message.sensor_id = static_cast<std::uint8_t>(reader.read_unsigned(8U));
    for (float& v : message.magnetic_field_ga) v = reader.read_float16();
    detail::read_dynamic_array(reader, message.magnetic_field_covariance, detail::ArrayLayout::kTailOptimized,
                               kFloat16Bits, read_float16);
  });
}

}  // namespace windhover::dronecan
