#include "firmware/protocol/messages/param_execute_opcode.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const ParamExecuteOpcodeRequest& request, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(request.opcode, 8U);
    writer.write_signed(request.argument, ParamExecuteOpcodeRequest::kArgumentBits);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, ParamExecuteOpcodeRequest& out,
                  TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, ParamExecuteOpcodeRequest& request) {
    request.opcode = static_cast<std::uint8_t>(reader.read_unsigned(8U));
    request.argument = reader.read_signed(ParamExecuteOpcodeRequest::kArgumentBits);
  });
}

EncodeResult encode(const ParamExecuteOpcodeResponse& response, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_signed(response.argument, ParamExecuteOpcodeResponse::kArgumentBits);
    writer.write_bool(response.ok);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, ParamExecuteOpcodeResponse& out,
                  TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, ParamExecuteOpcodeResponse& response) {
    response.argument = reader.read_signed(ParamExecuteOpcodeResponse::kArgumentBits);
    response.ok = reader.read_bool();
  });
}

}  // namespace windhover::dronecan
