// BitWriter / BitReader: bit order, saturation, truncation and error handling
// (docs/dronecan.md "Bit order", "Integer saturation"; UAVCAN v0 spec 3.5).
#include "firmware/protocol/bit_codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace windhover::dronecan {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes written(const BitWriter& writer, const std::array<std::uint8_t, 16>& buffer) {
  return Bytes(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(writer.byte_count()));
}

TEST(BitWriter, PacksInt14ExampleFromFacts) {
  // docs/dronecan.md: RawCommand [8191, -8192, 4096, -1] -> FF 7C 02 00 04 3F FF.
  std::array<std::uint8_t, 16> buffer{};
  BitWriter writer(buffer);
  for (const std::int64_t command : {8191, -8192, 4096, -1}) {
    writer.write_signed(command, 14);
  }
  ASSERT_TRUE(writer.ok());
  EXPECT_EQ(writer.bit_count(), 56U);
  EXPECT_EQ(written(writer, buffer), (Bytes{0xFF, 0x7C, 0x02, 0x00, 0x04, 0x3F, 0xFF}));
}

TEST(BitWriter, ByteAlignedIntegersArePlainLittleEndian) {
  std::array<std::uint8_t, 16> buffer{};
  BitWriter writer(buffer);
  writer.write_unsigned(0x12345678U, 32);
  writer.write_unsigned(0xBEEFU, 16);
  EXPECT_EQ(written(writer, buffer), (Bytes{0x78, 0x56, 0x34, 0x12, 0xEF, 0xBE}));
}

TEST(BitWriter, WritesEachPieceMsbFirst) {
  // bool 1, void6, bool 1 -> 1000 0001; then uint3 5 -> 101 + zero padding = 1010 0000.
  std::array<std::uint8_t, 16> buffer{};
  BitWriter writer(buffer);
  writer.write_bool(true);
  writer.write_void(6);
  writer.write_bool(true);
  writer.write_unsigned(5, 3);
  EXPECT_EQ(written(writer, buffer), (Bytes{0x81, 0xA0}));
}

TEST(BitWriter, CutsAnUnalignedValueIntoLittleEndianPieces) {
  // uint12 0xABC after 4 zero bits: low piece 0xBC, then the top 4 bits 0xA:
  // 0000 1011 | 1100 1010 -> 0B CA.
  std::array<std::uint8_t, 16> buffer{};
  BitWriter writer(buffer);
  writer.write_unsigned(0, 4);
  writer.write_unsigned(0xABC, 12);
  EXPECT_EQ(written(writer, buffer), (Bytes{0x0B, 0xCA}));
}

TEST(BitWriter, OverwritesDirtyBufferAndZeroPadsTheLastByte) {
  std::array<std::uint8_t, 16> buffer{};
  buffer.fill(0xFF);
  BitWriter writer(buffer);
  writer.write_unsigned(0, 3);
  EXPECT_EQ(written(writer, buffer), (Bytes{0x00}));
  EXPECT_EQ(buffer[1], 0xFF);  // bytes past byte_count() are not touched
}

TEST(BitWriter, SaturatesOutOfRangeValuesByDefault) {
  // docs/dronecan.md: RawCommand 10000 -> 8191 (pydronecan clamps); unsigned 300 into uint8 -> 255.
  std::array<std::uint8_t, 16> buffer{};
  BitWriter writer(buffer);
  writer.write_signed(10000, 14);
  writer.write_signed(-10000, 14);
  writer.write_unsigned(300, 8);
  BitReader reader(buffer);
  EXPECT_EQ(reader.read_signed(14), 8191);
  EXPECT_EQ(reader.read_signed(14), -8192);
  EXPECT_EQ(reader.read_unsigned(8), 255U);
}

TEST(BitWriter, TruncatedModeKeepsTheLowBits) {
  // docs/dronecan.md: dronecan_dsdlc sends 10000 as int14 -6384 (10000 - 16384).
  std::array<std::uint8_t, 16> buffer{};
  BitWriter writer(buffer);
  writer.write_signed(10000, 14, CastMode::kTruncated);
  writer.write_unsigned(300, 8, CastMode::kTruncated);
  BitReader reader(buffer);
  EXPECT_EQ(reader.read_signed(14), -6384);
  EXPECT_EQ(reader.read_unsigned(8), 300U - 256U);
}

TEST(BitWriter, Handles64BitExtremes) {
  std::array<std::uint8_t, 16> buffer{};
  BitWriter writer(buffer);
  writer.write_signed(std::numeric_limits<std::int64_t>::min(), 64);
  writer.write_unsigned(std::numeric_limits<std::uint64_t>::max(), 64);
  ASSERT_TRUE(writer.ok());
  BitReader reader(buffer);
  EXPECT_EQ(reader.read_signed(64), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(reader.read_unsigned(64), std::numeric_limits<std::uint64_t>::max());
}

TEST(BitWriter, ReportsBufferTooSmallAndStopsWriting) {
  std::array<std::uint8_t, 2> buffer{};
  BitWriter writer(buffer);
  writer.write_unsigned(0xFFF, 12);
  writer.write_unsigned(0x1F, 5);  // 17 bits > 16
  EXPECT_EQ(writer.error(), CodecError::kBufferTooSmall);
  EXPECT_EQ(writer.bit_count(), 12U);
  writer.write_unsigned(1, 1);  // fits, but errors are sticky
  EXPECT_EQ(writer.bit_count(), 12U);
  EXPECT_EQ(finish(writer).error, CodecError::kBufferTooSmall);
}

TEST(BitWriter, RejectsBitLengthsOutside1To64) {
  std::array<std::uint8_t, 16> buffer{};
  BitWriter zero(buffer);
  zero.write_unsigned(0, 0);
  EXPECT_EQ(zero.error(), CodecError::kInvalidBitLength);
  BitWriter too_wide(buffer);
  too_wide.write_signed(0, 65);
  EXPECT_EQ(too_wide.error(), CodecError::kInvalidBitLength);
}

TEST(BitReader, ReportsTruncationInsteadOfReadingPastThePayload) {
  const std::array<std::uint8_t, 1> payload{0xAB};
  BitReader reader(payload);
  EXPECT_EQ(reader.read_unsigned(4), 0xAU);
  EXPECT_EQ(reader.read_unsigned(5), 0U);  // only 4 bits left
  EXPECT_EQ(reader.error(), CodecError::kTruncated);
  EXPECT_EQ(reader.read_unsigned(1), 0U);  // sticky
  EXPECT_FALSE(reader.ok());
}

TEST(BitReader, ReadsEmptyPayloadAsTruncated) {
  BitReader reader(std::span<const std::uint8_t>{});
  EXPECT_EQ(reader.remaining_bits(), 0U);
  EXPECT_FALSE(reader.read_bool());
  EXPECT_EQ(reader.error(), CodecError::kTruncated);
}

TEST(BitReader, SignExtends) {
  const std::array<std::uint8_t, 1> payload{0b1110'0000};
  BitReader reader(payload);
  EXPECT_EQ(reader.read_signed(3), -1);
  EXPECT_EQ(reader.read_signed(2), 0);
}

TEST(BitReader, FloatsRoundTripBitExactly) {
  std::array<std::uint8_t, 16> buffer{};
  BitWriter writer(buffer);
  writer.write_bool(true);  // misalign on purpose
  writer.write_float32(-1.5e-7F);
  writer.write_float64(6.02214076e23);
  BitReader reader(buffer);
  EXPECT_TRUE(reader.read_bool());
  EXPECT_EQ(reader.read_float32(), -1.5e-7F);
  EXPECT_EQ(reader.read_float64(), 6.02214076e23);
}

TEST(BitCodec, RandomFieldSequencesRoundTrip) {
  // Property: any sequence of in-range fields of any widths reads back exactly.
  std::mt19937_64 rng(20240611U);
  for (int round = 0; round < 2000; ++round) {
    struct Field {
      unsigned bits;
      bool is_signed;
      std::uint64_t value;
    };
    std::vector<Field> fields;
    std::array<std::uint8_t, 64> buffer{};
    BitWriter writer(buffer);
    unsigned total = 0;
    while (true) {
      const auto bits = static_cast<unsigned>(rng() % 64U) + 1U;
      if (total + bits > buffer.size() * 8U) break;
      const bool is_signed = bits >= 2U && (rng() & 1U) != 0U;
      const std::uint64_t mask = bits == 64U ? ~0ULL : (1ULL << bits) - 1U;
      const std::uint64_t raw = rng() & mask;
      fields.push_back({bits, is_signed, raw});
      if (is_signed) {
        const bool negative = bits < 64U && ((raw >> (bits - 1U)) & 1U) != 0U;
        writer.write_signed(static_cast<std::int64_t>(negative ? raw | ~mask : raw), bits);
      } else {
        writer.write_unsigned(raw, bits);
      }
      total += bits;
    }
    ASSERT_TRUE(writer.ok());
    BitReader reader(buffer);
    for (const Field& field : fields) {
      const std::uint64_t mask = field.bits == 64U ? ~0ULL : (1ULL << field.bits) - 1U;
      const std::uint64_t got = field.is_signed ? static_cast<std::uint64_t>(reader.read_signed(field.bits))
                                                : reader.read_unsigned(field.bits);
      ASSERT_EQ(got & mask, field.value) << "round " << round << " width " << field.bits;
    }
    ASSERT_TRUE(reader.ok());
  }
}

TEST(ArrayLengthPrefix, IsCeilLog2OfMaxPlusOne) {
  // docs/dronecan.md "TAO": 4 bits for [<=9], 5 for [<=20]; the DSDL files: 7 for [<=80], 8 for [<=255].
  EXPECT_EQ(array_length_prefix_bits(1), 1U);
  EXPECT_EQ(array_length_prefix_bits(9), 4U);
  EXPECT_EQ(array_length_prefix_bits(15), 4U);
  EXPECT_EQ(array_length_prefix_bits(16), 5U);
  EXPECT_EQ(array_length_prefix_bits(20), 5U);
  EXPECT_EQ(array_length_prefix_bits(80), 7U);
  EXPECT_EQ(array_length_prefix_bits(255), 8U);
}

}  // namespace
}  // namespace windhover::dronecan
