// uavcan.protocol.param.GetSet (service DTID 11): read or write one parameter of a node, by name or
// by index (firmware/protocol/dsdl/uavcan/protocol/param/11.GetSet.uavcan; docs/dronecan.md). The unions
// Value and NumericValue are in param_value.hpp.
//
// Request (byte-aligned throughout: 13 + 3 tag bits are 2 bytes):
//   uint13 index          @0   ignored by the server when the name is not empty
//   Value value           @13  3-bit tag + field; empty = get, anything else = set
//   uint8[<=92] name      tail-optimised (last field): no prefix, length = bytes left
// Response:
//   void5, Value value            actual value after a set; empty (or empty name) = no such parameter
//   void5, Value default_value    optional
//   void6, NumericValue max_value optional, not for bool/string
//   void6, NumericValue min_value optional
//   uint8[<=92] name              tail-optimised (last field)
// Sizes (docs/dronecan.md; classic CAN, 7 payload bytes per frame, a 2-byte CRC when multi-frame):
//   request by index: 2 B (index + empty tag), 1 frame; by 12-char name: 14 B, 3 frames; set of a
//   float by 12-char name: 18 B, 3 frames; largest (128-byte string, 92-byte name) 223 B, 33 frames.
//   response, empty unions and no name: 4 B (1 frame); float value/default/max/min + 12-char name:
//   5+5+5+5 + 12 = 32 B, 5 frames; largest (two 128-byte strings, two int64, 92-byte name) 370 B,
//   54 frames. docs/dronecan.md's max bits (1791 / 2967) count the 7-bit name prefix TAO leaves out:
//   kMaxPayloadBytes = ceil(max bits / 8) (dronecan_dsdlc's *_MAX_SIZE).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/bounded_array.hpp"
#include "firmware/protocol/can_id.hpp"
#include "firmware/protocol/messages/param_value.hpp"

namespace windhover::dronecan {

struct ParamGetSetRequest {
  static constexpr std::uint16_t kDataTypeId = 11U;
  static constexpr TransferKind kKind = TransferKind::kServiceRequest;
  static constexpr std::uint64_t kSignature = 0xA7B622F939D1A4D5ULL;  // docs/dronecan.md
  static constexpr std::size_t kMaxPayloadBytes = 224U;               // ceil(1791 / 8)
  static constexpr std::size_t kMinPayloadBytes = 2U;                 // index + empty tag, no name
  static constexpr std::string_view kName = "uavcan.protocol.param.GetSet.Request";
  static constexpr std::size_t kMaxNameLength = 92U;
  static constexpr unsigned kIndexBits = 13U;
  static constexpr std::uint16_t kMaxIndex = 8191U;

  std::uint16_t index{0};  // uint13 (saturated on encode)
  ParamValue value{};
  BoundedArray<char, kMaxNameLength> name{};

  /// Reads parameter `index` (only to list the parameters: their order need not be stable).
  [[nodiscard]] static constexpr ParamGetSetRequest get_by_index(std::uint16_t index) noexcept {
    ParamGetSetRequest request;
    request.index = index;
    return request;
  }
  /// Reads parameter `name`; nullopt if the name is longer than 92 bytes.
  [[nodiscard]] static constexpr std::optional<ParamGetSetRequest> get_by_name(std::string_view name) noexcept {
    ParamGetSetRequest request;
    if (!request.name.assign(name)) {
      return std::nullopt;
    }
    return request;
  }
  /// Writes `value` to parameter `name` (an empty value makes it a read); nullopt if the name is
  /// longer than 92 bytes.
  [[nodiscard]] static constexpr std::optional<ParamGetSetRequest> set_by_name(std::string_view name,
                                                                               const ParamValue& value) noexcept {
    ParamGetSetRequest request;
    if (!request.name.assign(name)) {
      return std::nullopt;
    }
    request.value = value;
    return request;
  }

  friend constexpr bool operator==(const ParamGetSetRequest&, const ParamGetSetRequest&) = default;
};

struct ParamGetSetResponse {
  static constexpr std::uint16_t kDataTypeId = 11U;
  static constexpr TransferKind kKind = TransferKind::kServiceResponse;
  static constexpr std::uint64_t kSignature = ParamGetSetRequest::kSignature;
  static constexpr std::size_t kMaxPayloadBytes = 371U;  // ceil(2967 / 8)
  static constexpr std::size_t kMinPayloadBytes = 4U;    // 5+3, 5+3, 6+2, 6+2 bits, no name
  static constexpr std::string_view kName = "uavcan.protocol.param.GetSet.Response";
  static constexpr std::size_t kMaxNameLength = 92U;

  ParamValue value{};
  ParamValue default_value{};
  ParamNumericValue max_value{};
  ParamNumericValue min_value{};
  BoundedArray<char, kMaxNameLength> name{};

  /// The DSDL's rule: an empty name and/or an empty value means there is no such parameter.
  [[nodiscard]] constexpr bool exists() const noexcept { return !name.empty() && !value.is_empty(); }

  friend constexpr bool operator==(const ParamGetSetResponse&, const ParamGetSetResponse&) = default;
};

[[nodiscard]] EncodeResult encode(const ParamGetSetRequest& request, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
/// kTruncated, kInvalidUnionTag (tag 5..7), kArrayTooLong (a string length prefix above 128, or
/// more than 92 name bytes).
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, ParamGetSetRequest& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
[[nodiscard]] EncodeResult encode(const ParamGetSetResponse& response, std::span<std::uint8_t> payload,
                                  TailArrays tail_arrays = TailArrays::kOptimised) noexcept;
/// As the request; the void padding bits are not checked (pydronecan ignores them too).
[[nodiscard]] CodecError decode(std::span<const std::uint8_t> payload, ParamGetSetResponse& out,
                                TailArrays tail_arrays = TailArrays::kOptimised) noexcept;

}  // namespace windhover::dronecan
