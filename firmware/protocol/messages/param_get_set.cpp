#include "firmware/protocol/messages/param_get_set.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {
namespace {

constexpr unsigned kValuePaddingBits = 5U;    // void5 before each Value of the response
constexpr unsigned kNumericPaddingBits = 6U;  // void6 before each NumericValue

template <std::size_t N>
void write_name(BitWriter& writer, const BoundedArray<char, N>& name) noexcept {
  detail::write_dynamic_array(writer, name, detail::ArrayLayout::kTailOptimized,
                              [](BitWriter& w, char c) { w.write_unsigned(static_cast<std::uint8_t>(c), 8U); });
}

template <std::size_t N>
void read_name(BitReader& reader, BoundedArray<char, N>& name) noexcept {
  detail::read_dynamic_array(reader, name, detail::ArrayLayout::kTailOptimized, 8U,
                             [](BitReader& r) { return static_cast<char>(r.read_unsigned(8U)); });
}

}  // namespace

EncodeResult encode(const ParamGetSetRequest& request, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(request.index, ParamGetSetRequest::kIndexBits);
    write_fields(writer, request.value);
    write_name(writer, request.name);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, ParamGetSetRequest& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, ParamGetSetRequest& request) {
    request.index = static_cast<std::uint16_t>(reader.read_unsigned(ParamGetSetRequest::kIndexBits));
    read_fields(reader, request.value);
    read_name(reader, request.name);
  });
}

EncodeResult encode(const ParamGetSetResponse& response, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_void(kValuePaddingBits);
    write_fields(writer, response.value);
    writer.write_void(kValuePaddingBits);
    write_fields(writer, response.default_value);
    writer.write_void(kNumericPaddingBits);
    write_fields(writer, response.max_value);
    writer.write_void(kNumericPaddingBits);
    write_fields(writer, response.min_value);
    write_name(writer, response.name);
  });
}

CodecError decode(std::span<const std::uint8_t> payload, ParamGetSetResponse& out, TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, ParamGetSetResponse& response) {
    reader.skip(kValuePaddingBits);
    read_fields(reader, response.value);
    reader.skip(kValuePaddingBits);
    read_fields(reader, response.default_value);
    reader.skip(kNumericPaddingBits);
    read_fields(reader, response.max_value);
    reader.skip(kNumericPaddingBits);
    read_fields(reader, response.min_value);
    read_name(reader, response.name);
  });
}

}  // namespace windhover::dronecan
