#include "firmware/protocol/bit_codec.hpp"

#include <bit>
#include <limits>

#include "firmware/protocol/float16.hpp"

namespace windhover::dronecan {
namespace {

constexpr unsigned kMaxFieldBits = 64U;

constexpr std::uint64_t low_bits_mask(unsigned bit_length) noexcept {
  return bit_length >= 64U ? std::numeric_limits<std::uint64_t>::max() : (std::uint64_t{1} << bit_length) - 1U;
}

constexpr bool valid_bit_length(unsigned bit_length) noexcept {
  return bit_length >= 1U && bit_length <= kMaxFieldBits;
}

}  // namespace

// ---------------------------------------------------------------- BitWriter

bool BitWriter::reserve(std::size_t bit_length) noexcept {
  if (error_ != CodecError::kNone) {
    return false;
  }
  if (bit_length > buffer_.size() * 8U - bit_offset_) {
    error_ = CodecError::kBufferTooSmall;
    return false;
  }
  return true;
}

void BitWriter::write_piece(std::uint8_t piece, unsigned count) noexcept {
  // The piece occupies stream bits [offset, offset + count): it is left-aligned into a 16-bit
  // window starting at the current byte, then merged into at most two bytes.
  const std::size_t byte_index = bit_offset_ / 8U;
  const unsigned bit_in_byte = static_cast<unsigned>(bit_offset_ % 8U);
  const auto piece_mask = static_cast<unsigned>(low_bits_mask(count));
  const unsigned shift = 16U - bit_in_byte - count;
  const unsigned window_bits = (static_cast<unsigned>(piece) & piece_mask) << shift;
  const unsigned window_mask = piece_mask << shift;
  buffer_[byte_index] = static_cast<std::uint8_t>((buffer_[byte_index] & ~(window_mask >> 8U)) | (window_bits >> 8U));
  if (bit_in_byte + count > 8U) {
    buffer_[byte_index + 1U] =
        static_cast<std::uint8_t>((buffer_[byte_index + 1U] & ~window_mask) | (window_bits & 0xFFU));
  }
  bit_offset_ += count;
  // Zero the rest of the current byte so byte_count() bytes are always fully defined.
  const unsigned used_in_last = static_cast<unsigned>(bit_offset_ % 8U);
  if (used_in_last != 0U) {
    const std::size_t last = bit_offset_ / 8U;
    buffer_[last] = static_cast<std::uint8_t>(buffer_[last] & ~(0xFFU >> used_in_last));
  }
}

void BitWriter::write_raw(std::uint64_t value, unsigned bit_length) noexcept {
  if (!valid_bit_length(bit_length)) {
    if (error_ == CodecError::kNone) {
      error_ = CodecError::kInvalidBitLength;
    }
    return;
  }
  if (!reserve(bit_length)) {
    return;
  }
  unsigned remaining = bit_length;
  while (remaining > 0U) {  // little-endian pieces: low byte first, top N mod 8 bits last
    const unsigned count = remaining < 8U ? remaining : 8U;
    write_piece(static_cast<std::uint8_t>(value & 0xFFU), count);
    value >>= 8U;
    remaining -= count;
  }
}

void BitWriter::write_unsigned(std::uint64_t value, unsigned bit_length, CastMode cast) noexcept {
  const std::uint64_t max = low_bits_mask(bit_length);
  if (cast == CastMode::kSaturated && value > max) {
    value = max;
  }
  write_raw(value & max, bit_length);
}

void BitWriter::write_signed(std::int64_t value, unsigned bit_length, CastMode cast) noexcept {
  if (cast == CastMode::kSaturated && valid_bit_length(bit_length) && bit_length < 64U) {
    const std::int64_t max = static_cast<std::int64_t>(low_bits_mask(bit_length - 1U));
    const std::int64_t min = -max - 1;
    value = value > max ? max : (value < min ? min : value);
  }
  write_raw(static_cast<std::uint64_t>(value) & low_bits_mask(bit_length), bit_length);
}

void BitWriter::write_bool(bool value) noexcept { write_raw(value ? 1U : 0U, 1U); }

void BitWriter::write_float16(float value, CastMode cast) noexcept {
  write_raw(cast == CastMode::kSaturated ? float16_bits_from_float(value) : float16_bits_from_float_truncated(value),
            16U);
}

void BitWriter::write_float32(float value) noexcept { write_raw(std::bit_cast<std::uint32_t>(value), 32U); }

void BitWriter::write_float64(double value) noexcept { write_raw(std::bit_cast<std::uint64_t>(value), 64U); }

void BitWriter::write_void(unsigned bit_length) noexcept { write_raw(0U, bit_length); }

// ---------------------------------------------------------------- BitReader

std::uint8_t BitReader::read_piece(unsigned count) noexcept {
  const std::size_t byte_index = bit_offset_ / 8U;
  const unsigned bit_in_byte = static_cast<unsigned>(bit_offset_ % 8U);
  unsigned window = static_cast<unsigned>(payload_[byte_index]) << 8U;
  if (bit_in_byte + count > 8U) {
    window |= payload_[byte_index + 1U];
  }
  bit_offset_ += count;
  return static_cast<std::uint8_t>((window >> (16U - bit_in_byte - count)) & low_bits_mask(count));
}

std::uint64_t BitReader::read_raw(unsigned bit_length) noexcept {
  if (error_ != CodecError::kNone) {
    return 0U;
  }
  if (!valid_bit_length(bit_length)) {
    error_ = CodecError::kInvalidBitLength;
    return 0U;
  }
  if (bit_length > remaining_bits()) {
    error_ = CodecError::kTruncated;
    bit_offset_ = payload_.size() * 8U;  // consumed: nothing after a truncation is valid
    return 0U;
  }
  std::uint64_t value = 0U;
  unsigned shift = 0U;
  while (shift < bit_length) {
    const unsigned count = bit_length - shift < 8U ? bit_length - shift : 8U;
    value |= std::uint64_t{read_piece(count)} << shift;
    shift += count;
  }
  return value;
}

std::uint64_t BitReader::read_unsigned(unsigned bit_length) noexcept { return read_raw(bit_length); }

std::int64_t BitReader::read_signed(unsigned bit_length) noexcept {
  std::uint64_t raw = read_raw(bit_length);
  if (bit_length >= 1U && bit_length < 64U && ((raw >> (bit_length - 1U)) & 1U) != 0U) {
    raw |= ~low_bits_mask(bit_length);  // sign-extend
  }
  return static_cast<std::int64_t>(raw);
}

bool BitReader::read_bool() noexcept { return read_raw(1U) != 0U; }

float BitReader::read_float16() noexcept { return float_from_float16_bits(static_cast<std::uint16_t>(read_raw(16U))); }

float BitReader::read_float32() noexcept { return std::bit_cast<float>(static_cast<std::uint32_t>(read_raw(32U))); }

double BitReader::read_float64() noexcept { return std::bit_cast<double>(read_raw(64U)); }

void BitReader::skip(unsigned bit_length) noexcept { static_cast<void>(read_raw(bit_length)); }

}  // namespace windhover::dronecan
