#include "firmware/protocol/messages/param_value.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

void write_fields(BitWriter& writer, const ParamValue& value) noexcept {
  using Tag = ParamValue::Tag;
  switch (value.tag) {
    case Tag::kEmpty:
    case Tag::kIntegerValue:
    case Tag::kRealValue:
    case Tag::kBooleanValue:
    case Tag::kStringValue:
      break;
    default:
      writer.fail(CodecError::kInvalidUnionTag);
      return;
  }
  writer.write_unsigned(static_cast<std::uint8_t>(value.tag), ParamValue::kTagBits);
  switch (value.tag) {
    case Tag::kEmpty:
      break;
    case Tag::kIntegerValue:
      writer.write_signed(value.integer_value, 64U);
      break;
    case Tag::kRealValue:
      writer.write_float32(value.real_value);
      break;
    case Tag::kBooleanValue:
      writer.write_unsigned(value.boolean_value, 8U);
      break;
    case Tag::kStringValue:
      detail::write_dynamic_array(writer, value.string_value, detail::ArrayLayout::kLengthPrefixed,
                                  [](BitWriter& w, char c) { w.write_unsigned(static_cast<std::uint8_t>(c), 8U); });
      break;
  }
}

void read_fields(BitReader& reader, ParamValue& value) noexcept {
  using Tag = ParamValue::Tag;
  const std::uint64_t tag = reader.read_unsigned(ParamValue::kTagBits);
  if (!reader.ok()) {
    return;
  }
  switch (tag) {
    case 0U:
      value.tag = Tag::kEmpty;
      break;
    case 1U:
      value.tag = Tag::kIntegerValue;
      value.integer_value = reader.read_signed(64U);
      break;
    case 2U:
      value.tag = Tag::kRealValue;
      value.real_value = reader.read_float32();
      break;
    case 3U:
      value.tag = Tag::kBooleanValue;
      value.boolean_value = static_cast<std::uint8_t>(reader.read_unsigned(8U));
      break;
    case 4U:
      value.tag = Tag::kStringValue;
      detail::read_dynamic_array(reader, value.string_value, detail::ArrayLayout::kLengthPrefixed, 8U,
                                 [](BitReader& r) { return static_cast<char>(r.read_unsigned(8U)); });
      break;
    default:
      reader.fail(CodecError::kInvalidUnionTag);
      break;
  }
}

void write_fields(BitWriter& writer, const ParamNumericValue& value) noexcept {
  using Tag = ParamNumericValue::Tag;
  switch (value.tag) {
    case Tag::kEmpty:
    case Tag::kIntegerValue:
    case Tag::kRealValue:
      break;
    default:
      writer.fail(CodecError::kInvalidUnionTag);
      return;
  }
  writer.write_unsigned(static_cast<std::uint8_t>(value.tag), ParamNumericValue::kTagBits);
  switch (value.tag) {
    case Tag::kEmpty:
      break;
    case Tag::kIntegerValue:
      writer.write_signed(value.integer_value, 64U);
      break;
    case Tag::kRealValue:
      writer.write_float32(value.real_value);
      break;
  }
}

void read_fields(BitReader& reader, ParamNumericValue& value) noexcept {
  using Tag = ParamNumericValue::Tag;
  const std::uint64_t tag = reader.read_unsigned(ParamNumericValue::kTagBits);
  if (!reader.ok()) {
    return;
  }
  switch (tag) {
    case 0U:
      value.tag = Tag::kEmpty;
      break;
    case 1U:
      value.tag = Tag::kIntegerValue;
      value.integer_value = reader.read_signed(64U);
      break;
    case 2U:
      value.tag = Tag::kRealValue;
      value.real_value = reader.read_float32();
      break;
    default:
      reader.fail(CodecError::kInvalidUnionTag);
      break;
  }
}

}  // namespace windhover::dronecan
