#include "firmware/protocol/messages/ahrs_solution.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {
namespace {

constexpr unsigned kTimestampBits = 56U;
constexpr unsigned kFloat16Bits = 16U;

void write_float16(BitWriter& writer, float value) { writer.write_float16(value); }
float read_float16(BitReader& reader) { return reader.read_float16(); }

}  // namespace

EncodeResult encode(const AhrsSolution& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  using detail::ArrayLayout;
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(message.timestamp_usec, kTimestampBits, CastMode::kTruncated);
    for (const float q : message.orientation_xyzw) {
      writer.write_float16(q);
    }
    writer.write_void(4U);
    detail::write_dynamic_array(writer, message.orientation_covariance, ArrayLayout::kLengthPrefixed, write_float16);
    for (const float w : message.angular_velocity) {
      writer.write_float16(w);
    }
    writer.write_void(4U);
    detail::write_dynamic_array(writer, message.angular_velocity_covariance, ArrayLayout::kLengthPrefixed,
                                write_float16);
    for (const float a : message.linear_acceleration) {
      writer.write_float16(a);
    }
    detail::write_dynamic_array(writer, message.linear_acceleration_covariance, ArrayLayout::kTailOptimized,
                                write_float16);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, AhrsSolution& out, TailArrays tail_arrays) noexcept {
  using detail::ArrayLayout;
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, AhrsSolution& message) {
    message.timestamp_usec = reader.read_unsigned(kTimestampBits);
    for (float& q : message.orientation_xyzw) {
      q = reader.read_float16();
    }
    reader.skip(4U);
    detail::read_dynamic_array(reader, message.orientation_covariance, ArrayLayout::kLengthPrefixed, kFloat16Bits,
                               read_float16);
    for (float& w : message.angular_velocity) {
      w = reader.read_float16();
    }
    reader.skip(4U);
    detail::read_dynamic_array(reader, message.angular_velocity_covariance, ArrayLayout::kLengthPrefixed, kFloat16Bits,
                               read_float16);
    for (float& a : message.linear_acceleration) {
      a = reader.read_float16();
    }
    detail::read_dynamic_array(reader, message.linear_acceleration_covariance, ArrayLayout::kTailOptimized,
                               kFloat16Bits, read_float16);
  });
}

}  // namespace windhover::dronecan
