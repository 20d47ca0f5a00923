#include "firmware/protocol/messages/external_pose.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {
namespace {

constexpr unsigned kTimestampBits = 56U;

}  // namespace

EncodeResult encode(const ExternalPose& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(message.timestamp_usec, kTimestampBits, CastMode::kTruncated);
    for (const float v : message.position_m) writer.write_float32(v);
    for (const float v : message.position_std_m) writer.write_float16(v);
    writer.write_float32(message.yaw_rad);
    writer.write_float16(message.yaw_std_rad);
    writer.write_bool(message.yaw_valid);
    writer.write_void(7U);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, ExternalPose& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, ExternalPose& message) {
    message.timestamp_usec = reader.read_unsigned(kTimestampBits);
    for (float& v : message.position_m) v = reader.read_float32();
    for (float& v : message.position_std_m) v = reader.read_float16();
    message.yaw_rad = reader.read_float32();
    message.yaw_std_rad = reader.read_float16();
    message.yaw_valid = reader.read_bool();
    reader.skip(7U);
  });
}

}  // namespace windhover::dronecan
