// uavcan.protocol.GetNodeInfo (service DTID 1) and its nested types SoftwareVersion and
// HardwareVersion (docs/dronecan.md; .uavcan files in firmware/protocol/dsdl/uavcan/protocol/).
//
// Request: empty. Response (all byte-aligned):
//   NodeStatus status                         56 bits
//   SoftwareVersion software_version         120 bits: uint8 major, uint8 minor,
//                                             uint8 optional_field_flags, uint32 vcs_commit,
//                                             uint64 image_crc
//   HardwareVersion hardware_version          uint8 major, uint8 minor, uint8[16] unique_id,
//                                             uint8[<=255] certificate_of_authenticity
//                                             (8-bit length prefix: not the last field)
//   uint8[<=80] name                          tail-optimised: no prefix, length = bytes left
// A response with an 18-character name and no certificate is 59 bytes, 9 frames (docs/dronecan.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/bounded_array.hpp"
#include "firmware/protocol/can_id.hpp"
#include "firmware/protocol/messages/node_status.hpp"

namespace windhover::dronecan {

struct SoftwareVersion {
  static constexpr std::uint64_t kSignature = 0xDD46FD376527FEA1ULL;  // docs/dronecan.md, nested type
  static constexpr std::string_view kName = "uavcan.protocol.SoftwareVersion";
  static constexpr std::uint8_t kOptionalFieldFlagVcsCommit = 1U;
  static constexpr std::uint8_t kOptionalFieldFlagImageCrc = 2U;

  std::uint8_t major{0};
  std::uint8_t minor{0};
  std::uint8_t optional_field_flags{0};
  std::uint32_t vcs_commit{0};
  std::uint64_t image_crc{0};

  friend constexpr bool operator==(const SoftwareVersion&, const SoftwareVersion&) = default;
};

struct HardwareVersion {
  static constexpr std::uint64_t kSignature = 0x0AD5C4C933F4A0C4ULL;  // docs/dronecan.md, nested type
  static constexpr std::string_view kName = "uavcan.protocol.HardwareVersion";
  static constexpr std::size_t kUniqueIdBytes = 16U;
  static constexpr std::size_t kMaxCertificateBytes = 255U;

  std::uint8_t major{0};
  std::uint8_t minor{0};
  std::array<std::uint8_t, kUniqueIdBytes> unique_id{};                            // all zero = unknown
  BoundedArray<std::uint8_t, kMaxCertificateBytes> certificate_of_authenticity{};  // send empty

  friend constexpr bool operator==(const HardwareVersion&, const HardwareVersion&) = default;
};

struct GetNodeInfoRequest {
  static constexpr std::uint16_t kDataTypeId = 1U;
  static constexpr TransferKind kKind = TransferKind::kServiceRequest;
  static constexpr std::uint64_t kSignature = 0xEE468A8121C46A9EULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 0U;
  static constexpr std::size_t kMinPayloadBytes = 0U;
  static constexpr std::string_view kName = "uavcan.protocol.GetNodeInfo.Request";

  friend constexpr bool operator==(const GetNodeInfoRequest&, const GetNodeInfoRequest&) = default;
};

struct GetNodeInfoResponse {
  static constexpr std::uint16_t kDataTypeId = 1U;
  static constexpr TransferKind kKind = TransferKind::kServiceResponse;
  static constexpr std::uint64_t kSignature = GetNodeInfoRequest::kSignature;
  // ceil(3015 / 8): docs/dronecan.md max bits (which count the 7-bit name prefix that TAO leaves out),
  // equal to dronecan_dsdlc's UAVCAN_PROTOCOL_GETNODEINFO_RESPONSE_MAX_SIZE.
  static constexpr std::size_t kMaxPayloadBytes = 377U;
  // Shortest valid encoding: 7 + 15 + (2 + 16 + 1 length byte) bytes, empty certificate and name.
  // (docs/dronecan.md's 320 min bits leave the certificate's length prefix out.)
  static constexpr std::size_t kMinPayloadBytes = 41U;
  static constexpr std::string_view kName = "uavcan.protocol.GetNodeInfo.Response";
  static constexpr std::size_t kMaxNameLength = 80U;

  NodeStatus status{};
  SoftwareVersion software_version{};
  HardwareVersion hardware_version{};
  BoundedArray<char, kMaxNameLength> name{};  // e.g. "org.windhover.fc"; lowercase, digits, ._-

  friend constexpr bool operator==(const GetNodeInfoResponse&, const GetNodeInfoResponse&) = default;
};

void write_fields(BitWriter& writer, const SoftwareVersion& version) noexcept;
void read_fields(BitReader& reader, SoftwareVersion& version) noexcept;
void write_fields(BitWriter& writer, const HardwareVersion& version) noexcept;
void read_fields(BitReader& reader, HardwareVersion& version) noexcept;

[[nodiscard]] EncodeResult encode(const GetNodeInfoRequest& request, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
/// The request has no fields; any payload decodes (surplus bytes are ignored).
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, GetNodeInfoRequest& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] EncodeResult encode(const GetNodeInfoResponse& response, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, GetNodeInfoResponse& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
