#include "firmware/protocol/messages/param_value.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

namespace {

// Tags 0..2 name the same fields in both unions (param_value.hpp): Empty, int64 integer_value,
// float32 real_value. Value adds 3 boolean_value and 4 string_value.
template <typename Union>
void write_numeric_field(BitWriter& writer, const Union& value) noexcept {
  if (value.tag == Union::Tag::kIntegerValue) {
    writer.write_signed(value.integer_value, 64U);
  } else if (value.tag == Union::Tag::kRealValue) {
    writer.write_float32(value.real_value);
  }
}

template <typename Union>
void read_numeric_field(BitReader& reader, Union& value) noexcept {
  if (value.tag == Union::Tag::kIntegerValue) {
    value.integer_value = reader.read_signed(64U);
  } else if (value.tag == Union::Tag::kRealValue) {
    value.real_value = reader.read_float32();
  }
}

void write_value_field(BitWriter& writer, const ParamValue& value) noexcept {
  if (value.tag == ParamValue::Tag::kBooleanValue) {
    writer.write_unsigned(value.boolean_value, 8U);
  } else if (value.tag == ParamValue::Tag::kStringValue) {
    detail::write_dynamic_array(writer, value.string_value, detail::ArrayLayout::kLengthPrefixed,
                                [](BitWriter& w, char c) { w.write_unsigned(static_cast<std::uint8_t>(c), 8U); });
  } else {
    write_numeric_field(writer, value);
  }
}

void read_value_field(BitReader& reader, ParamValue& value) noexcept {
  if (value.tag == ParamValue::Tag::kBooleanValue) {
    value.boolean_value = static_cast<std::uint8_t>(reader.read_unsigned(8U));
  } else if (value.tag == ParamValue::Tag::kStringValue) {
    detail::read_dynamic_array(reader, value.string_value, detail::ArrayLayout::kLengthPrefixed, 8U,
                               [](BitReader& r) { return static_cast<char>(r.read_unsigned(8U)); });
  } else {
    read_numeric_field(reader, value);
  }
}

}  // namespace

void write_fields(BitWriter& writer, const ParamValue& value) noexcept {
  detail::write_union(writer, value, write_value_field);
}

void read_fields(BitReader& reader, ParamValue& value) noexcept { detail::read_union(reader, value, read_value_field); }

void write_fields(BitWriter& writer, const ParamNumericValue& value) noexcept {
  detail::write_union(writer, value, write_numeric_field<ParamNumericValue>);
}

void read_fields(BitReader& reader, ParamNumericValue& value) noexcept {
  detail::read_union(reader, value, read_numeric_field<ParamNumericValue>);
}

}  // namespace windhover::dronecan
