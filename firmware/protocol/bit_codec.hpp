// Bit-level serialisation of DSDL fields over a caller-provided fixed buffer (UAVCAN v0 spec
// section 3.5 "Data serialization"; docs/dronecan.md "Bit order").
//
// Fields are packed back to back with no alignment, MSB-first in each byte. An N-bit value is cut
// into little-endian pieces (the low 8 bits first, the top N mod 8 bits last) and each piece is
// written MSB-first, so byte-aligned integers come out as plain little-endian.
// Example (docs/dronecan.md): int14 [8191, -8192, 4096, -1] -> FF 7C 02 00 04 3F FF.
//
// Errors are sticky: after the first failure (writing past the buffer, reading past the payload,
// a bit length outside 1..64) nothing more is written or read, reads return 0, and `error()`
// reports the first failure. Callers check once at the end. Nothing is ever undefined behaviour.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace windhover::dronecan {

/// Why an encode or decode failed.
enum class CodecError : std::uint8_t {
  kNone = 0,
  kBufferTooSmall,    // encode: the output buffer cannot hold the serialised value
  kTruncated,         // decode: the payload ends before the type's fields do
  kArrayTooLong,      // decode: a length prefix or TAO element count exceeds the DSDL maximum
  kInvalidBitLength,  // a field width outside 1..64 (a programming error in a codec)
  kInvalidUnionTag    // a union tag naming no field (decode: from the wire; encode: a bad enum value)
};

/// Short stable name of a codec error, for logs and the candump tool.
[[nodiscard]] constexpr const char* codec_error_name(CodecError error) noexcept {
  switch (error) {
    case CodecError::kNone:
      return "none";
    case CodecError::kBufferTooSmall:
      return "buffer_too_small";
    case CodecError::kTruncated:
      return "truncated";
    case CodecError::kArrayTooLong:
      return "array_too_long";
    case CodecError::kInvalidBitLength:
      return "invalid_bit_length";
    case CodecError::kInvalidUnionTag:
      return "invalid_union_tag";
  }
  return "unknown";
}

/// DSDL cast mode (spec section 3.3 "Cast mode"): what happens to a value the field cannot hold.
enum class CastMode : std::uint8_t {
  kSaturated,  // clamp to the field's range (the DSDL default; RawCommand 10000 -> 8191)
  kTruncated   // keep the low bits (ints) / overflow to infinity (float16)
};

/// Width of the length prefix of a dynamic array `T[<=max_length]`: ceil(log2(max_length + 1))
/// bits (docs/dronecan.md "TAO": 4 bits for [<=9], 5 for [<=20], 7 for [<=80], 8 for [<=255]).
[[nodiscard]] constexpr unsigned array_length_prefix_bits(std::size_t max_length) noexcept {
  unsigned bits = 0U;
  while ((std::size_t{1} << bits) <= max_length) {
    ++bits;
  }
  return bits;
}

/// Whether the last dynamic array of a top-level type is tail-optimised (no length prefix). It is
/// on classic CAN and off on CAN FD (docs/dronecan.md "Tail array optimisation", docs/canfd.md).
enum class TailArrays : std::uint8_t { kOptimised, kPrefixed };

/// Serialises DSDL fields into `buffer`. Bits not yet written are left as they were, so callers
/// use `byte_count()` bytes; the last partial byte is zero-padded (spec 3.5: padding is zero).
class BitWriter {
 public:
  explicit BitWriter(std::span<std::uint8_t> buffer, TailArrays tail_arrays = TailArrays::kOptimised) noexcept
      : buffer_(buffer), tail_arrays_(tail_arrays) {}

  /// uintN (N = 1..64). Saturated: values above 2^N - 1 become 2^N - 1. Truncated: low N bits.
  void write_unsigned(std::uint64_t value, unsigned bit_length, CastMode cast = CastMode::kSaturated) noexcept;
  /// intN (N = 1..64), two's complement. Saturated: clamp to [-2^(N-1), 2^(N-1) - 1].
  void write_signed(std::int64_t value, unsigned bit_length, CastMode cast = CastMode::kSaturated) noexcept;
  void write_bool(bool value) noexcept;
  /// float16 (see float16.hpp for the rounding and the saturation rule).
  void write_float16(float value, CastMode cast = CastMode::kSaturated) noexcept;
  /// float32 / float64: IEEE bits as is (+-inf and NaN pass through; no saturation needed for a
  /// float going into a float32 field).
  void write_float32(float value) noexcept;
  void write_float64(double value) noexcept;
  /// voidN padding: N zero bits.
  void write_void(unsigned bit_length) noexcept;

  [[nodiscard]] std::size_t bit_count() const noexcept { return bit_offset_; }
  /// Bytes used so far (the last one zero-padded).
  [[nodiscard]] std::size_t byte_count() const noexcept { return (bit_offset_ + 7U) / 8U; }
  [[nodiscard]] TailArrays tail_arrays() const noexcept { return tail_arrays_; }
  [[nodiscard]] bool ok() const noexcept { return error_ == CodecError::kNone; }
  [[nodiscard]] CodecError error() const noexcept { return error_; }
  /// Records a codec-level failure found by the caller (e.g. a union tag naming no field); sticky
  /// like the writer's own errors, the first one wins, and nothing more is written.
  void fail(CodecError error) noexcept {
    if (error_ == CodecError::kNone) {
      error_ = error;
    }
  }

 private:
  // Writes the low `bit_length` (1..64) bits of `value` in little-endian pieces.
  void write_raw(std::uint64_t value, unsigned bit_length) noexcept;
  // Writes the low `count` (1..8) bits of `piece` MSB-first at the current offset.
  void write_piece(std::uint8_t piece, unsigned count) noexcept;
  bool reserve(std::size_t bit_length) noexcept;

  std::span<std::uint8_t> buffer_;
  TailArrays tail_arrays_;
  std::size_t bit_offset_{0U};
  CodecError error_{CodecError::kNone};
};

/// Deserialises DSDL fields from a received payload. Reading past its end sets kTruncated.
class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> payload, TailArrays tail_arrays = TailArrays::kOptimised) noexcept
      : payload_(payload), tail_arrays_(tail_arrays) {}

  [[nodiscard]] std::uint64_t read_unsigned(unsigned bit_length) noexcept;
  /// intN, sign-extended to 64 bits.
  [[nodiscard]] std::int64_t read_signed(unsigned bit_length) noexcept;
  [[nodiscard]] bool read_bool() noexcept;
  [[nodiscard]] float read_float16() noexcept;
  [[nodiscard]] float read_float32() noexcept;
  [[nodiscard]] double read_float64() noexcept;
  /// Skips voidN padding. Its bits are not checked (pydronecan ignores non-zero padding too).
  void skip(unsigned bit_length) noexcept;

  /// Bits left in the payload (what a tail-optimised array gets its length from).
  [[nodiscard]] std::size_t remaining_bits() const noexcept { return payload_.size() * 8U - bit_offset_; }
  [[nodiscard]] std::size_t bit_offset() const noexcept { return bit_offset_; }
  [[nodiscard]] TailArrays tail_arrays() const noexcept { return tail_arrays_; }
  [[nodiscard]] bool ok() const noexcept { return error_ == CodecError::kNone; }
  [[nodiscard]] CodecError error() const noexcept { return error_; }
  /// Records a codec-level failure found by the caller (e.g. an array too long); sticky like the
  /// reader's own errors, the first one wins.
  void fail(CodecError error) noexcept {
    if (error_ == CodecError::kNone) {
      error_ = error;
    }
  }

 private:
  std::uint64_t read_raw(unsigned bit_length) noexcept;
  std::uint8_t read_piece(unsigned count) noexcept;

  std::span<const std::uint8_t> payload_;
  TailArrays tail_arrays_;
  std::size_t bit_offset_{0U};
  CodecError error_{CodecError::kNone};
};

/// Result of serialising a whole message: the payload length to put into a transfer.
struct EncodeResult {
  CodecError error{CodecError::kNone};
  std::size_t payload_bytes{0U};
  [[nodiscard]] constexpr bool ok() const noexcept { return error == CodecError::kNone; }
};

/// Packs the writer's state into an EncodeResult (what every message encoder returns).
[[nodiscard]] inline EncodeResult finish(const BitWriter& writer) noexcept {
  return writer.ok() ? EncodeResult{CodecError::kNone, writer.byte_count()} : EncodeResult{writer.error(), 0U};
}

}  // namespace windhover::dronecan
