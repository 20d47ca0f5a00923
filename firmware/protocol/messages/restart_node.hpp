// uavcan.protocol.RestartNode (service DTID 5): ask a node to restart
// (firmware/protocol/dsdl/uavcan/protocol/5.RestartNode.uavcan).
//   Request  (40 bits, 5 B, 1 frame): uint40 magic_number; the node must refuse the request unless
//            it equals MAGIC_NUMBER 0xACCE551B1E (on the wire: 1E 1B 55 CE AC)
//   Response (1 bit, 1 B, 1 frame):   bool ok @0 (the MSB of the byte)
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/can_id.hpp"

namespace windhover::dronecan {

struct RestartNodeRequest {
  static constexpr std::uint16_t kDataTypeId = 5U;
  static constexpr TransferKind kKind = TransferKind::kServiceRequest;
  static constexpr std::uint64_t kSignature = 0x569E05394A3017F0ULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 5U;                 // 40 bits
  static constexpr std::size_t kMinPayloadBytes = 5U;
  static constexpr std::string_view kName = "uavcan.protocol.RestartNode.Request";
  static constexpr std::uint64_t kMagicNumber = 0xACCE551B1EULL;  // DSDL MAGIC_NUMBER (uint40)
  static constexpr unsigned kMagicNumberBits = 40U;

  /// A request to restart: set to kMagicNumber (the default 0 is a request a node must refuse).
  std::uint64_t magic_number{0};  // uint40, saturated on encode

  /// The request a node may act on.
  [[nodiscard]] static constexpr RestartNodeRequest restart() noexcept { return RestartNodeRequest{kMagicNumber}; }
  [[nodiscard]] constexpr bool magic_number_valid() const noexcept { return magic_number == kMagicNumber; }

  friend constexpr bool operator==(const RestartNodeRequest&, const RestartNodeRequest&) = default;
};

struct RestartNodeResponse {
  static constexpr std::uint16_t kDataTypeId = 5U;
  static constexpr TransferKind kKind = TransferKind::kServiceResponse;
  static constexpr std::uint64_t kSignature = RestartNodeRequest::kSignature;
  static constexpr std::size_t kMaxPayloadBytes = 1U;  // 1 bit
  static constexpr std::size_t kMinPayloadBytes = 1U;
  static constexpr std::string_view kName = "uavcan.protocol.RestartNode.Response";

  bool ok{false};

  friend constexpr bool operator==(const RestartNodeResponse&, const RestartNodeResponse&) = default;
};

[[nodiscard]] EncodeResult encode(const RestartNodeRequest& request, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
/// Any magic number decodes (checking it is the server's job: magic_number_valid()).
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, RestartNodeRequest& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] EncodeResult encode(const RestartNodeResponse& response, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, RestartNodeResponse& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
