#include "firmware/protocol/messages/restart_node.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const RestartNodeRequest& request, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(request.magic_number, RestartNodeRequest::kMagicNumberBits);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, RestartNodeRequest& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, RestartNodeRequest& request) {
    request.magic_number = reader.read_unsigned(RestartNodeRequest::kMagicNumberBits);
  });
}

EncodeResult encode(const RestartNodeResponse& response, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) { writer.write_bool(response.ok); });
}

CodecError decode(std::span<const std::uint8_t> payload, RestartNodeResponse& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, RestartNodeResponse& response) {
    response.ok = reader.read_bool();
  });
}

}  // namespace windhover::dronecan
