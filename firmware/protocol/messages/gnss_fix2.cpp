#include "firmware/protocol/messages/gnss_fix2.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {
namespace {

constexpr unsigned kTimestampBits = 56U;
constexpr unsigned kFloat16Bits = 16U;
constexpr unsigned kEcefPositionBits = 36U;

void write_float16(BitWriter& writer, float value) { writer.write_float16(value); }
float read_float16(BitReader& reader) { return reader.read_float16(); }

}  // namespace

void write_fields(BitWriter& writer, const EcefPositionVelocity& ecef) noexcept {
  for (const float v : ecef.velocity_xyz) writer.write_float32(v);
  for (const std::int64_t p : ecef.position_xyz_mm) writer.write_signed(p, kEcefPositionBits);
  writer.write_void(6U);
  // Inside an element of Fix2's tail array: never tail-optimised.
  detail::write_dynamic_array(writer, ecef.covariance, detail::ArrayLayout::kLengthPrefixed, write_float16);
}

void read_fields(BitReader& reader, EcefPositionVelocity& ecef) noexcept {
  for (float& v : ecef.velocity_xyz) v = reader.read_float32();
  for (std::int64_t& p : ecef.position_xyz_mm) p = reader.read_signed(kEcefPositionBits);
  reader.skip(6U);
  detail::read_dynamic_array(reader, ecef.covariance, detail::ArrayLayout::kLengthPrefixed, kFloat16Bits, read_float16);
}

EncodeResult encode(const GnssFix2& message, std::span<std::uint8_t> payload, TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(message.timestamp_usec, kTimestampBits, CastMode::kTruncated);
    writer.write_unsigned(message.gnss_timestamp_usec, kTimestampBits, CastMode::kTruncated);
    writer.write_unsigned(message.gnss_time_standard, 3U);
    writer.write_void(13U);
    writer.write_unsigned(message.num_leap_seconds, 8U);
    writer.write_signed(message.longitude_deg_1e8, 37U);
    writer.write_signed(message.latitude_deg_1e8, 37U);
    writer.write_signed(message.height_ellipsoid_mm, 27U);
    writer.write_signed(message.height_msl_mm, 27U);
    for (const float v : message.ned_velocity) writer.write_float32(v);
    writer.write_unsigned(message.sats_used, 6U);
    writer.write_unsigned(message.status, 2U);
    writer.write_unsigned(message.mode, 4U);
    writer.write_unsigned(message.sub_mode, 6U);
    detail::write_dynamic_array(writer, message.covariance, detail::ArrayLayout::kLengthPrefixed, write_float16);
    writer.write_float16(message.pdop);
    detail::write_dynamic_array(writer, message.ecef_position_velocity, detail::ArrayLayout::kTailOptimized,
                                [](BitWriter& w, const EcefPositionVelocity& ecef) { write_fields(w, ecef); });
  });
}

CodecError decode(std::span<const std::uint8_t> payload, GnssFix2& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, GnssFix2& message) {
    message.timestamp_usec = reader.read_unsigned(kTimestampBits);
    message.gnss_timestamp_usec = reader.read_unsigned(kTimestampBits);
    message.gnss_time_standard = static_cast<std::uint8_t>(reader.read_unsigned(3U));
    reader.skip(13U);
    message.num_leap_seconds = static_cast<std::uint8_t>(reader.read_unsigned(8U));
    message.longitude_deg_1e8 = reader.read_signed(37U);
    message.latitude_deg_1e8 = reader.read_signed(37U);
    message.height_ellipsoid_mm = static_cast<std::int32_t>(reader.read_signed(27U));
    message.height_msl_mm = static_cast<std::int32_t>(reader.read_signed(27U));
    for (float& v : message.ned_velocity) v = reader.read_float32();
    message.sats_used = static_cast<std::uint8_t>(reader.read_unsigned(6U));
    message.status = static_cast<std::uint8_t>(reader.read_unsigned(2U));
    message.mode = static_cast<std::uint8_t>(reader.read_unsigned(4U));
    message.sub_mode = static_cast<std::uint8_t>(reader.read_unsigned(6U));
    detail::read_dynamic_array(reader, message.covariance, detail::ArrayLayout::kLengthPrefixed, kFloat16Bits,
                               read_float16);
    message.pdop = reader.read_float16();
    detail::read_tail_array_of_composites(reader, message.ecef_position_velocity,
                                          [](BitReader& r, EcefPositionVelocity& ecef) { read_fields(r, ecef); });
  });
}

}  // namespace windhover::dronecan
