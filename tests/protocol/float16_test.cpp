// float16 conversions (docs/dronecan.md "float16"; see firmware/protocol/float16.hpp for the rules).
#include "firmware/protocol/float16.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "firmware/protocol/bit_codec.hpp"

namespace windhover::dronecan {
namespace {

// Reference: the float formulation of libcanard's canardConvertNativeFloatToFloat16 (the
// "round half away from zero" variant of the well-known float->half trick), written from its
// description: drop the 12 bits below the rounding bit, rescale the exponent by multiplying with
// 2^-112, add half an output ulp (bit 12), clamp to infinity, shift down by 13.
std::uint16_t reference_libcanard_float16(float value) {
  std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
  const std::uint32_t sign = bits & 0x80000000U;
  bits ^= sign;
  std::uint32_t out = 0;
  if (bits >= 0x7F800000U) {
    out = bits > 0x7F800000U ? 0x7FFFU : 0x7C00U;
  } else {
    bits &= ~0xFFFU;
    const float scaled = std::bit_cast<float>(bits) * std::bit_cast<float>(15U << 23U);
    bits = std::bit_cast<std::uint32_t>(scaled) + 0x1000U;
    bits = bits > (31U << 23U) ? (31U << 23U) : bits;
    out = bits >> 13U;
  }
  return static_cast<std::uint16_t>(out | (sign >> 16U));
}

TEST(Float16, RoundsHalfAwayFromZeroLikeLibcanard) {
  // docs/dronecan.md: 1 + 2^-11 -> 0x3C01 (IEEE half-even would give 0x3C00); 2049 -> 2050 (0x6801).
  EXPECT_EQ(float16_bits_from_float(1.0F + 0x1p-11F), 0x3C01U);
  EXPECT_EQ(float16_bits_from_float(2049.0F), 0x6801U);
  EXPECT_EQ(float_from_float16_bits(0x6801U), 2050.0F);
  EXPECT_EQ(float16_bits_from_float(-2049.0F), 0xE801U);
  // Just below the halfway point rounds down.
  EXPECT_EQ(float16_bits_from_float(std::nextafter(1.0F + 0x1p-11F, 0.0F)), 0x3C00U);
}

TEST(Float16, MatchesFactsExamples) {
  // docs/dronecan.md: 16.8 -> 16.796875, 313.15 K -> 313.25 (half 0x4C33 / 0x5CE5, checked with
  // python3 struct.pack('<e', x), for which these values are not ties).
  EXPECT_EQ(float16_bits_from_float(16.8F), 0x4C33U);
  EXPECT_EQ(float_from_float16_bits(0x4C33U), 16.796875F);
  EXPECT_EQ(float16_bits_from_float(313.15F), 0x5CE5U);
  EXPECT_EQ(float_from_float16_bits(0x5CE5U), 313.25F);
  EXPECT_EQ(float16_bits_from_float(1.0F), 0x3C00U);
  EXPECT_EQ(float16_bits_from_float(-2.0F), 0xC000U);
}

TEST(Float16, EncodesNanAs7FFFKeepingTheSign) {
  EXPECT_EQ(float16_bits_from_float(std::numeric_limits<float>::quiet_NaN()), 0x7FFFU);
  EXPECT_EQ(float16_bits_from_float_truncated(std::numeric_limits<float>::quiet_NaN()), 0x7FFFU);
  EXPECT_EQ(float16_bits_from_float(-std::numeric_limits<float>::quiet_NaN()), 0xFFFFU);
  EXPECT_TRUE(std::isnan(float_from_float16_bits(0x7FFFU)));
  EXPECT_TRUE(std::isnan(float_from_float16_bits(0x7E00U)));
}

TEST(Float16, SaturatedModeClampsToPlusMinus65504) {
  // docs/dronecan.md: pydronecan saturates |x| > 65504, +-inf included, to +-65504 (0x7BFF).
  constexpr float kInf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(float16_bits_from_float(65504.0F), 0x7BFFU);
  EXPECT_EQ(float16_bits_from_float(65519.0F), 0x7BFFU);
  EXPECT_EQ(float16_bits_from_float(65520.0F), 0x7BFFU);
  EXPECT_EQ(float16_bits_from_float(1.0e6F), 0x7BFFU);
  EXPECT_EQ(float16_bits_from_float(kInf), 0x7BFFU);
  EXPECT_EQ(float16_bits_from_float(-kInf), 0xFBFFU);
  EXPECT_EQ(float16_bits_from_float(-1.0e9F), 0xFBFFU);
}

TEST(Float16, TruncatedModeOverflowsToInfinityLikeLibcanard) {
  // docs/dronecan.md: libcanard/dronecan_dsdlc: inf or >= 65520 -> 0x7C00.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(float16_bits_from_float_truncated(65519.0F), 0x7BFFU);
  EXPECT_EQ(float16_bits_from_float_truncated(65520.0F), 0x7C00U);
  EXPECT_EQ(float16_bits_from_float_truncated(1.0e6F), 0x7C00U);
  EXPECT_EQ(float16_bits_from_float_truncated(kInf), 0x7C00U);
  EXPECT_EQ(float16_bits_from_float_truncated(-kInf), 0xFC00U);
  EXPECT_EQ(float_from_float16_bits(0x7C00U), kInf);
  EXPECT_EQ(float_from_float16_bits(0xFC00U), -kInf);
}

TEST(Float16, HandlesSubnormals) {
  // Half subnormals are multiples of 2^-24; the smallest normal is 2^-14 (IEEE 754 binary16).
  EXPECT_EQ(float16_bits_from_float(0x1p-24F), 0x0001U);
  EXPECT_EQ(float16_bits_from_float(0x1p-25F), 0x0001U);  // exactly half an ulp: away from 0
  EXPECT_EQ(float16_bits_from_float(std::nextafter(0x1p-25F, 0.0F)), 0x0000U);
  EXPECT_EQ(float16_bits_from_float(3.0F * 0x1p-25F), 0x0002U);  // 1.5 ulp -> 2
  EXPECT_EQ(float16_bits_from_float(0x1p-14F - 0x1p-24F), 0x03FFU);
  EXPECT_EQ(float16_bits_from_float(0x1p-14F), 0x0400U);
  EXPECT_EQ(float16_bits_from_float(-0x1p-24F), 0x8001U);
  EXPECT_EQ(float16_bits_from_float(1.0e-30F), 0x0000U);
  EXPECT_EQ(float_from_float16_bits(0x0001U), 0x1p-24F);
  EXPECT_EQ(float_from_float16_bits(0x03FFU), 1023.0F * 0x1p-24F);
  EXPECT_EQ(float_from_float16_bits(0x8200U), -512.0F * 0x1p-24F);
}

TEST(Float16, KeepsNegativeZero) {
  EXPECT_EQ(float16_bits_from_float(-0.0F), 0x8000U);
  EXPECT_EQ(float16_bits_from_float(-1.0e-30F), 0x8000U);
  const float decoded = float_from_float16_bits(0x8000U);
  EXPECT_EQ(decoded, 0.0F);
  EXPECT_TRUE(std::signbit(decoded));
}

TEST(Float16, EveryFiniteHalfRoundTripsExactly) {
  int finite = 0;
  for (std::uint32_t half = 0; half <= 0xFFFFU; ++half) {
    const auto bits = static_cast<std::uint16_t>(half);
    if ((bits & 0x7C00U) == 0x7C00U) {
      continue;  // inf / NaN
    }
    ++finite;
    const float value = float_from_float16_bits(bits);
    ASSERT_EQ(float16_bits_from_float(value), bits) << std::hex << half;
    ASSERT_EQ(float16_bits_from_float_truncated(value), bits) << std::hex << half;
  }
  EXPECT_EQ(finite, 63488);  // 65536 - 2 * 1024 inf/NaN patterns
}

TEST(Float16, TruncatedModeIsBitIdenticalToLibcanardFloatAlgorithm) {
  // Sweep 2^32 / 4099 (~1M) float32 bit patterns of both signs, plus every float32 within 3 ulp
  // of every half value and of every midpoint between halves, where rounding decides.
  for (std::uint64_t pattern = 0; pattern <= 0xFFFFFFFFULL; pattern += 4099U) {
    const float value = std::bit_cast<float>(static_cast<std::uint32_t>(pattern));
    ASSERT_EQ(float16_bits_from_float_truncated(value), reference_libcanard_float16(value)) << std::hex << pattern;
  }
  for (std::uint32_t half = 0; half < 0x7C00U; ++half) {
    const float low = float_from_float16_bits(static_cast<std::uint16_t>(half));
    const float high = float_from_float16_bits(static_cast<std::uint16_t>(half + 1U));
    const std::uint32_t low_bits = std::bit_cast<std::uint32_t>(low);
    const std::uint32_t mid_bits = std::bit_cast<std::uint32_t>((low + high) * 0.5F);
    for (const std::uint32_t centre : {low_bits, mid_bits}) {
      for (std::uint32_t offset = 0; offset <= 6U; ++offset) {
        const std::uint32_t candidate = centre + offset - 3U;
        for (const std::uint32_t sign : {0U, 0x80000000U}) {
          const float value = std::bit_cast<float>((candidate & 0x7FFFFFFFU) | sign);
          ASSERT_EQ(float16_bits_from_float_truncated(value), reference_libcanard_float16(value))
              << std::hex << candidate;
        }
      }
    }
  }
}

TEST(Float16, BitCodecUsesSaturationUnlessTheFieldIsTruncated) {
  std::array<std::uint8_t, 8> buffer{};
  BitWriter writer(buffer);
  writer.write_float16(1.0e6F);
  writer.write_float16(1.0e6F, CastMode::kTruncated);
  writer.write_float16(16.8F);
  EXPECT_EQ(buffer[0], 0xFF);  // 0x7BFF little-endian
  EXPECT_EQ(buffer[1], 0x7B);
  EXPECT_EQ(buffer[2], 0x00);  // 0x7C00
  EXPECT_EQ(buffer[3], 0x7C);
  BitReader reader(buffer);
  EXPECT_EQ(reader.read_float16(), 65504.0F);
  EXPECT_EQ(reader.read_float16(), std::numeric_limits<float>::infinity());
  EXPECT_EQ(reader.read_float16(), 16.796875F);
}

// The conversions are constexpr.
static_assert(float16_bits_from_float(1.0F) == 0x3C00U);
static_assert(float_from_float16_bits(0x3C00U) == 1.0F);

}  // namespace
}  // namespace windhover::dronecan
