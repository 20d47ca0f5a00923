// uavcan.protocol.param.ExecuteOpcode (service DTID 10): save the parameters to non-volatile
// storage or erase it (firmware/protocol/dsdl/uavcan/protocol/param/10.ExecuteOpcode.uavcan).
//   Request  (56 bits, 7 B, 1 frame): uint8 opcode @0, int48 argument @8 (reserved, keep 0)
//   Response (49 bits, 7 B, 1 frame): int48 argument @0 (0 if ok, else an error code), bool ok @48
// Other opcodes may be defined later, so any opcode decodes; the server decides.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct ParamExecuteOpcodeRequest {
  static constexpr std::uint16_t kDataTypeId = 10U;
  static constexpr TransferKind kKind = TransferKind::kServiceRequest;
  static constexpr std::uint64_t kSignature = 0x3B131AC5EB69D2CDULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 7U;                 // 56 bits
  static constexpr std::size_t kMinPayloadBytes = 7U;
  static constexpr std::string_view kName = "uavcan.protocol.param.ExecuteOpcode.Request";

  static constexpr std::uint8_t kOpcodeSave = 0U;   // save all parameters to non-volatile storage
  static constexpr std::uint8_t kOpcodeErase = 1U;  // clear the storage (defaults after a restart)
  static constexpr unsigned kArgumentBits = 48U;
  static constexpr std::int64_t kMinArgument = -(std::int64_t{1} << 47);
  static constexpr std::int64_t kMaxArgument = (std::int64_t{1} << 47) - 1;

  std::uint8_t opcode{kOpcodeSave};
  std::int64_t argument{0};  // int48, saturated on encode

  friend constexpr bool operator==(const ParamExecuteOpcodeRequest&, const ParamExecuteOpcodeRequest&) = default;
};

struct ParamExecuteOpcodeResponse {
  static constexpr std::uint16_t kDataTypeId = 10U;
  static constexpr TransferKind kKind = TransferKind::kServiceResponse;
  static constexpr std::uint64_t kSignature = ParamExecuteOpcodeRequest::kSignature;
  static constexpr std::size_t kMaxPayloadBytes = 7U;  // ceil(49 / 8)
  static constexpr std::size_t kMinPayloadBytes = 7U;
  static constexpr std::string_view kName = "uavcan.protocol.param.ExecuteOpcode.Response";
  static constexpr unsigned kArgumentBits = ParamExecuteOpcodeRequest::kArgumentBits;

  std::int64_t argument{0};  // int48: kept 0 when ok, else an error code
  bool ok{false};

  friend constexpr bool operator==(const ParamExecuteOpcodeResponse&, const ParamExecuteOpcodeResponse&) = default;
};

[[nodiscard]] EncodeResult encode(const ParamExecuteOpcodeRequest& request, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, ParamExecuteOpcodeRequest& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] EncodeResult encode(const ParamExecuteOpcodeResponse& response, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, ParamExecuteOpcodeResponse& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
