// Helpers shared by the message codecs: whole-payload encode/decode and DSDL dynamic arrays with
// and without tail array optimisation (UAVCAN v0 spec section 3.5 "Data serialization";
// docs/dronecan.md "Tail array optimisation").
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/bounded_array.hpp"

namespace windhover::dronecan::detail {

/// Whether a dynamic array is the last field of the top-level type (then, on classic CAN, it has
/// no length prefix and its length is whatever payload is left).
enum class ArrayLayout : std::uint8_t { kLengthPrefixed, kTailOptimized };

/// Serialises `write_fields(writer)` into `payload`.
template <typename WriteFields>
[[nodiscard]] EncodeResult encode_payload(std::span<std::uint8_t> payload, TailArrays tail_arrays,
                                          WriteFields&& write_fields) noexcept {
  BitWriter writer(payload, tail_arrays);
  write_fields(writer);
  return finish(writer);
}

/// Deserialises a `Message` with `read_fields(reader, message)`. All or nothing: `out` is
/// assigned only if every field was read (the price is one `Message` on the stack). Bytes after the last field are
/// ignored (pydronecan does the same; the receiver already rejects payloads longer than the type's maximum).
template <typename Message, typename ReadFields>
[[nodiscard]] CodecError decode_payload(std::span<const std::uint8_t> payload, TailArrays tail_arrays, Message& out,
                                        ReadFields&& read_fields) noexcept {
  Message decoded{};
  BitReader reader(payload, tail_arrays);
  read_fields(reader, decoded);
  if (!reader.ok()) {
    return reader.error();
  }
  out = decoded;
  return CodecError::kNone;
}

/// Whether an array declared `layout` is tail-optimised on this transfer: only the last field's
/// array, and only when the writer or reader says so (never on CAN FD, docs/canfd.md).
[[nodiscard]] constexpr bool tail_optimised(ArrayLayout layout, TailArrays tail_arrays) noexcept {
  return layout == ArrayLayout::kTailOptimized && tail_arrays == TailArrays::kOptimised;
}

/// Writes a DSDL dynamic array `T[<=N]`: a ceil(log2(N+1))-bit length prefix unless tail
/// optimised, then each element through `write_element(writer, element)`.
template <typename T, std::size_t N, typename WriteElement>
void write_dynamic_array(BitWriter& writer, const BoundedArray<T, N>& array, ArrayLayout layout,
                         WriteElement&& write_element) noexcept {
  if (!tail_optimised(layout, writer.tail_arrays())) {
    writer.write_unsigned(array.size(), array_length_prefix_bits(N));
  }
  for (const T& element : array) {
    write_element(writer, element);
  }
}

/// Reads a DSDL dynamic array `T[<=N]` of `element_bits`-bit elements. Tail optimised: the count
/// is remaining_bits / element_bits (docs/dronecan.md: RawCommand count = payload_bits // 14); surplus
/// bits below one element are padding. A count above N fails with kArrayTooLong.
template <typename T, std::size_t N, typename ReadElement>
void read_dynamic_array(BitReader& reader, BoundedArray<T, N>& array, ArrayLayout layout, unsigned element_bits,
                        ReadElement&& read_element) noexcept {
  std::size_t count = 0U;
  if (tail_optimised(layout, reader.tail_arrays())) {
    count = reader.remaining_bits() / element_bits;
  } else {
    count = static_cast<std::size_t>(reader.read_unsigned(array_length_prefix_bits(N)));
  }
  if (!reader.ok()) {
    return;
  }
  if (!array.resize(count)) {
    reader.fail(CodecError::kArrayTooLong);
    return;
  }
  for (T& element : array) {
    element = read_element(reader);
  }
}

/// Reads a tail-optimised DSDL dynamic array of a composite type whose elements vary in length
/// (e.g. Fix2's `ECEFPositionVelocity[<=1]`, whose own covariance array keeps its length prefix:
/// inside an element nothing is tail-optimised). The element count is not a division here:
/// elements are read with `read_element(reader, element)` until fewer than 8 bits are left, which
/// can only be the last byte's padding (TAO applies to elements of at least 8 bits; pydronecan
/// reads such an array the same way). One more element than N fails with kArrayTooLong; an element
/// cut short by the end of the payload fails with kTruncated.
template <typename T, std::size_t N, typename ReadElement>
void read_tail_array_of_composites(BitReader& reader, BoundedArray<T, N>& array, ReadElement&& read_element) noexcept {
  array.clear();
  if (reader.tail_arrays() == TailArrays::kPrefixed) {
    const auto count = static_cast<std::size_t>(reader.read_unsigned(array_length_prefix_bits(N)));
    if (!reader.ok()) {
      return;
    }
    if (!array.resize(count)) {
      reader.fail(CodecError::kArrayTooLong);
      return;
    }
    for (T& element : array) {
      read_element(reader, element);
    }
    return;
  }
  while (reader.ok() && reader.remaining_bits() >= 8U) {
    if (!array.resize(array.size() + 1U)) {
      reader.fail(CodecError::kArrayTooLong);
      return;
    }
    read_element(reader, array[array.size() - 1U]);
  }
}

/// Writes a DSDL union (UAVCAN v0 spec 3.3 "Unions"; the tag layout of each is in its header, e.g.
/// param_value.hpp): the Union::kTagBits tag, then the one field it names, through
/// `write_field(writer, value)`. Tags are 0..Union::kFieldCount - 1; any other value of the enum
/// names no field: kInvalidUnionTag, and nothing is written.
template <typename Union, typename WriteField>
void write_union(BitWriter& writer, const Union& value, WriteField&& write_field) noexcept {
  static_assert(Union::kFieldCount <= (1U << Union::kTagBits), "the tag must be able to name every field");
  const auto tag = static_cast<std::uint64_t>(value.tag);
  if (tag >= Union::kFieldCount) {
    writer.fail(CodecError::kInvalidUnionTag);
    return;
  }
  writer.write_unsigned(tag, Union::kTagBits);
  write_field(writer, value);
}

/// Reads a DSDL union: the tag into value.tag, then the field it names through
/// `read_field(reader, value)`. A tag that names no field fails with kInvalidUnionTag.
template <typename Union, typename ReadField>
void read_union(BitReader& reader, Union& value, ReadField&& read_field) noexcept {
  static_assert(Union::kFieldCount <= (1U << Union::kTagBits), "the tag must be able to name every field");
  const std::uint64_t tag = reader.read_unsigned(Union::kTagBits);
  if (!reader.ok()) {
    return;
  }
  if (tag >= Union::kFieldCount) {
    reader.fail(CodecError::kInvalidUnionTag);
    return;
  }
  value.tag = static_cast<typename Union::Tag>(tag);
  read_field(reader, value);
}

}  // namespace windhover::dronecan::detail
