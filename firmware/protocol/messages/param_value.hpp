// uavcan.protocol.param.Value and uavcan.protocol.param.NumericValue: the unions that GetSet
// carries (firmware/protocol/dsdl/uavcan/protocol/param/Value.uavcan, NumericValue.uavcan;
// nested types, docs/dronecan.md: Value 3..1035 bits, NumericValue 2..66 bits).
//
// A DSDL union (UAVCAN v0 spec 3.3 "Unions") is a tag of ceil(log2(field count)) bits naming the
// one field that follows; the other fields are not on the wire.
//   Value, 3-bit tag:        0 Empty empty          (nothing follows)
//                            1 int64 integer_value  (64 bits)
//                            2 float32 real_value   (32 bits, IEEE bits as is)
//                            3 uint8 boolean_value  (8 bits)
//                            4 uint8[<=128] string_value (8-bit length prefix, then the bytes:
//                              never tail-optimised, Value is never the last field of GetSet)
//                            5..7: no field, kInvalidUnionTag
//   NumericValue, 2-bit tag: 0 Empty empty, 1 int64 integer_value, 2 float32 real_value;
//                            3: no field, kInvalidUnionTag
// GetSet puts void5 in front of each Value and void6 in front of each NumericValue, so every value
// starts and ends on a byte boundary (e.g. void5 + tag 1 + int64 = 9 bytes).
//
// In C++ a union is a tag plus one member per field: only the member the tag names is encoded,
// compared and meaningful after a decode (the others stay value-initialised).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/bounded_array.hpp"

namespace windhover::dronecan {

struct ParamValue {
  static constexpr std::uint64_t kSignature = 0x29F14BF484727267ULL;  // docs/dronecan.md, nested type
  static constexpr std::string_view kName = "uavcan.protocol.param.Value";
  static constexpr unsigned kTagBits = 3U;
  static constexpr std::size_t kMaxStringLength = 128U;

  enum class Tag : std::uint8_t { kEmpty = 0, kIntegerValue = 1, kRealValue = 2, kBooleanValue = 3, kStringValue = 4 };
  static constexpr unsigned kFieldCount = 5U;  // tags 0..4

  Tag tag{Tag::kEmpty};
  std::int64_t integer_value{0};
  float real_value{0.0F};
  std::uint8_t boolean_value{0};  // DSDL uint8 (for alignment): 0 false, anything else true
  BoundedArray<char, kMaxStringLength> string_value{};

  [[nodiscard]] static constexpr ParamValue empty() noexcept { return ParamValue{}; }
  [[nodiscard]] static constexpr ParamValue of_integer(std::int64_t value) noexcept {
    ParamValue v;
    v.tag = Tag::kIntegerValue;
    v.integer_value = value;
    return v;
  }
  [[nodiscard]] static constexpr ParamValue of_real(float value) noexcept {
    ParamValue v;
    v.tag = Tag::kRealValue;
    v.real_value = value;
    return v;
  }
  [[nodiscard]] static constexpr ParamValue of_boolean(bool value) noexcept {
    ParamValue v;
    v.tag = Tag::kBooleanValue;
    v.boolean_value = value ? 1U : 0U;
    return v;
  }
  /// nullopt if `text` is longer than 128 bytes.
  [[nodiscard]] static constexpr std::optional<ParamValue> of_string(std::string_view text) noexcept {
    ParamValue v;
    v.tag = Tag::kStringValue;
    if (!v.string_value.assign(text)) {
      return std::nullopt;
    }
    return v;
  }

  [[nodiscard]] constexpr bool is_empty() const noexcept { return tag == Tag::kEmpty; }

  /// Equal when the tags and the fields they name are equal.
  friend constexpr bool operator==(const ParamValue& a, const ParamValue& b) noexcept {
    if (a.tag != b.tag) {
      return false;
    }
    switch (a.tag) {
      case Tag::kEmpty:
        return true;
      case Tag::kIntegerValue:
        return a.integer_value == b.integer_value;
      case Tag::kRealValue:
        return a.real_value == b.real_value;
      case Tag::kBooleanValue:
        return a.boolean_value == b.boolean_value;
      case Tag::kStringValue:
        return a.string_value == b.string_value;
    }
    return true;  // the same invalid tag
  }
};

struct ParamNumericValue {
  static constexpr std::uint64_t kSignature = 0x0DA6D6FEA22E3587ULL;  // docs/dronecan.md, nested type
  static constexpr std::string_view kName = "uavcan.protocol.param.NumericValue";
  static constexpr unsigned kTagBits = 2U;

  enum class Tag : std::uint8_t { kEmpty = 0, kIntegerValue = 1, kRealValue = 2 };
  static constexpr unsigned kFieldCount = 3U;  // tags 0..2

  Tag tag{Tag::kEmpty};
  std::int64_t integer_value{0};
  float real_value{0.0F};

  [[nodiscard]] static constexpr ParamNumericValue empty() noexcept { return ParamNumericValue{}; }
  [[nodiscard]] static constexpr ParamNumericValue of_integer(std::int64_t value) noexcept {
    ParamNumericValue v;
    v.tag = Tag::kIntegerValue;
    v.integer_value = value;
    return v;
  }
  [[nodiscard]] static constexpr ParamNumericValue of_real(float value) noexcept {
    ParamNumericValue v;
    v.tag = Tag::kRealValue;
    v.real_value = value;
    return v;
  }

  [[nodiscard]] constexpr bool is_empty() const noexcept { return tag == Tag::kEmpty; }

  friend constexpr bool operator==(const ParamNumericValue& a, const ParamNumericValue& b) noexcept {
    if (a.tag != b.tag) {
      return false;
    }
    switch (a.tag) {
      case Tag::kEmpty:
        return true;
      case Tag::kIntegerValue:
        return a.integer_value == b.integer_value;
      case Tag::kRealValue:
        return a.real_value == b.real_value;
    }
    return true;
  }
};

/// Field-level codecs (the unions are nested in GetSet). An encode with a tag outside the enum
/// fails with kInvalidUnionTag; a decode of a tag that names no field fails likewise.
void write_fields(BitWriter& writer, const ParamValue& value) noexcept;
void read_fields(BitReader& reader, ParamValue& value) noexcept;
void write_fields(BitWriter& writer, const ParamNumericValue& value) noexcept;
void read_fields(BitReader& reader, ParamNumericValue& value) noexcept;

}  // namespace windhover::dronecan
