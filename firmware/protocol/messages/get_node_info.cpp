#include "firmware/protocol/messages/get_node_info.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

void write_fields(BitWriter& writer, const SoftwareVersion& version) noexcept {
  writer.write_unsigned(version.major, 8U);
  writer.write_unsigned(version.minor, 8U);
  writer.write_unsigned(version.optional_field_flags, 8U);
  writer.write_unsigned(version.vcs_commit, 32U);
  writer.write_unsigned(version.image_crc, 64U);
}

void read_fields(BitReader& reader, SoftwareVersion& version) noexcept {
  version.major = static_cast<std::uint8_t>(reader.read_unsigned(8U));
  version.minor = static_cast<std::uint8_t>(reader.read_unsigned(8U));
  version.optional_field_flags = static_cast<std::uint8_t>(reader.read_unsigned(8U));
  version.vcs_commit = static_cast<std::uint32_t>(reader.read_unsigned(32U));
  version.image_crc = reader.read_unsigned(64U);
}

void write_fields(BitWriter& writer, const HardwareVersion& version) noexcept {
  writer.write_unsigned(version.major, 8U);
  writer.write_unsigned(version.minor, 8U);
  for (const std::uint8_t byte : version.unique_id) {
    writer.write_unsigned(byte, 8U);
  }
  // Not the last field of GetNodeInfo.Response, so never tail-optimised.
  detail::write_dynamic_array(writer, version.certificate_of_authenticity, detail::ArrayLayout::kLengthPrefixed,
                              [](BitWriter& w, std::uint8_t byte) { w.write_unsigned(byte, 8U); });
}

void read_fields(BitReader& reader, HardwareVersion& version) noexcept {
  version.major = static_cast<std::uint8_t>(reader.read_unsigned(8U));
  version.minor = static_cast<std::uint8_t>(reader.read_unsigned(8U));
  for (std::uint8_t& byte : version.unique_id) {
    byte = static_cast<std::uint8_t>(reader.read_unsigned(8U));
  }
  detail::read_dynamic_array(reader, version.certificate_of_authenticity, detail::ArrayLayout::kLengthPrefixed, 8U,
                             [](BitReader& r) { return static_cast<std::uint8_t>(r.read_unsigned(8U)); });
}

EncodeResult encode(const GetNodeInfoRequest& /*request*/, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [](BitWriter& /*writer*/) {});
}

CodecError decode(std::span<const std::uint8_t> payload, GetNodeInfoRequest& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& /*reader*/, GetNodeInfoRequest&) {});
}

EncodeResult encode(const GetNodeInfoResponse& response, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    write_fields(writer, response.status);
    write_fields(writer, response.software_version);
    write_fields(writer, response.hardware_version);
    detail::write_dynamic_array(writer, response.name, detail::ArrayLayout::kTailOptimized,
                                [](BitWriter& w, char c) { w.write_unsigned(static_cast<std::uint8_t>(c), 8U); });
  });
}

CodecError decode(std::span<const std::uint8_t> payload, GetNodeInfoResponse& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, GetNodeInfoResponse& response) {
    read_fields(reader, response.status);
    read_fields(reader, response.software_version);
    read_fields(reader, response.hardware_version);
    detail::read_dynamic_array(reader, response.name, detail::ArrayLayout::kTailOptimized, 8U,
                               [](BitReader& r) { return static_cast<char>(r.read_unsigned(8U)); });
  });
}

}  // namespace windhover::dronecan
