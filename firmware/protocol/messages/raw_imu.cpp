#include "firmware/protocol/messages/raw_imu.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {
namespace {

constexpr unsigned kTimestampBits = 56U;
constexpr unsigned kFloat16Bits = 16U;

void write_float16(BitWriter& writer, float value) { writer.write_float16(value); }
float read_float16(BitReader& reader) { return reader.read_float16(); }

}  // namespace

EncodeResult encode(const RawImu& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(message.timestamp_usec, kTimestampBits, CastMode::kTruncated);
    writer.write_float32(message.integration_interval);
    for (const float v : message.rate_gyro_latest) writer.write_float16(v);
    for (const float v : message.rate_gyro_integral) writer.write_float32(v);
    for (const float v : message.accelerometer_latest) writer.write_float16(v);
    for (const float v : message.accelerometer_integral) writer.write_float32(v);
    detail::write_dynamic_array(writer, message.covariance, detail::ArrayLayout::kTailOptimized, write_float16);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, RawImu& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, RawImu& message) {
    message.timestamp_usec = reader.read_unsigned(kTimestampBits);
    message.integration_interval = reader.read_float32();
    for (float& v : message.rate_gyro_latest) v = reader.read_float16();
    for (float& v : message.rate_gyro_integral) v = reader.read_float32();
    for (float& v : message.accelerometer_latest) v = reader.read_float16();
    for (float& v : message.accelerometer_integral) v = reader.read_float32();
    detail::read_dynamic_array(reader, message.covariance, detail::ArrayLayout::kTailOptimized, kFloat16Bits,
                               read_float16);
  });
}

}  // namespace windhover::dronecan
