// IEEE 754 binary16 conversions as DroneCAN does them (docs/dronecan.md "float16").
//
// Encoding rounds half away from zero, like libcanard's canardConvertNativeFloatToFloat16 (and
// pydronecan's f16_from_f32), not IEEE round-half-even: 1 + 2^-11 -> 0x3C01, 2049 -> 2050.
// This file does the same rounding with integer arithmetic only, so the result does not depend on
// the FPU's flush-to-zero or rounding mode (libcanard's float multiply produces float32
// subnormals for half subnormals; an FPU with flush-to-zero would turn those into 0). The float
// formulation and this one are bit-identical for every float32 (tests/protocol/float16_test.cpp
// sweeps them).
//
// Two cast modes (DSDL spec section 3.3 "Cast mode"):
//  * truncated (libcanard, dronecan_dsdlc): |x| that rounds past 65504 and +-inf -> +-inf (0x7C00).
//  * saturated (DSDL default, what pydronecan sends): |x| > 65504, +-inf included -> +-65504
//    (0x7BFF / 0xFBFF). Windhover encodes saturated unless a field is declared `truncated`: an
//    ESC voltage of 1e6 V is better sent as "very large" than as "infinite", and that is what a
//    DSDL-conforming encoder does.
// NaN -> 0x7FFF with the sign of the input kept (0xFFFF for a negative NaN), in both modes, exactly
// as libcanard; a positive quiet NaN (std::numeric_limits<float>::quiet_NaN()) gives 0x7FFF.
#pragma once

#include <bit>
#include <cstdint>

namespace windhover::dronecan {

inline constexpr std::uint16_t kFloat16PositiveInfinity = 0x7C00U;
inline constexpr std::uint16_t kFloat16CanonicalNan = 0x7FFFU;   // libcanard's NaN
inline constexpr std::uint16_t kFloat16MaxFiniteBits = 0x7BFFU;  // 65504
inline constexpr float kFloat16MaxFinite = 65504.0F;

/// float -> binary16 bits, truncated cast mode (libcanard exact): round half away from zero,
/// overflow and +-inf -> +-inf, NaN -> 0x7FFF | sign.
[[nodiscard]] constexpr std::uint16_t float16_bits_from_float_truncated(float value) noexcept {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
  const auto sign = static_cast<std::uint16_t>((bits >> 16U) & 0x8000U);
  const std::uint32_t magnitude = bits & 0x7FFFFFFFU;
  if (magnitude >= 0x7F800000U) {  // inf or NaN
    return static_cast<std::uint16_t>(sign |
                                      (magnitude > 0x7F800000U ? kFloat16CanonicalNan : kFloat16PositiveInfinity));
  }
  const auto exponent = static_cast<int>(magnitude >> 23U) - 127;  // unbiased float32 exponent
  const std::uint32_t mantissa = magnitude & 0x7FFFFFU;
  std::uint32_t half = 0U;
  if (exponent >= 16) {
    half = kFloat16PositiveInfinity;  // 2^16 and above cannot round to a finite half
  } else if (exponent >= -14) {
    // Normal half: rebias the exponent (127 -> 15), keep the top 10 mantissa bits, add the next
    // bit (the half-ulp) to round half away from zero. A carry out of the mantissa increments the
    // exponent, which is exactly right, and reaches 0x7C00 (inf) above 65519.99.
    half = (static_cast<std::uint32_t>(exponent + 15) << 10U) | (mantissa >> 13U);
    half += (mantissa >> 12U) & 1U;
  } else if (exponent >= -25) {
    // Subnormal half (units of 2^-24): value = (1.mantissa) * 2^exponent
    // = full_mantissa * 2^(exponent - 23) = full_mantissa * 2^(exponent + 1) units.
    const std::uint32_t full_mantissa = mantissa | 0x800000U;
    const auto shift = static_cast<unsigned>(-(exponent + 1));  // 14..24
    half = (full_mantissa >> shift) + ((full_mantissa >> (shift - 1U)) & 1U);
  }  // else: below 2^-25, rounds to (signed) zero
  return static_cast<std::uint16_t>(sign | half);
}

/// float -> binary16 bits, saturated cast mode (the DSDL default): as the truncated mode, but
/// |x| > 65504 (+-inf included) becomes +-65504 first. NaN is not a number to saturate: 0x7FFF|sign.
[[nodiscard]] constexpr std::uint16_t float16_bits_from_float(float value) noexcept {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
  const std::uint32_t magnitude = bits & 0x7FFFFFFFU;
  if (magnitude <= 0x7F800000U && magnitude > std::bit_cast<std::uint32_t>(kFloat16MaxFinite)) {
    return static_cast<std::uint16_t>(((bits >> 16U) & 0x8000U) | kFloat16MaxFiniteBits);
  }
  return float16_bits_from_float_truncated(value);
}

/// binary16 bits -> float, exact (every half is representable as a float). NaN payloads are
/// kept (shifted into the float32 mantissa), so a NaN decodes to a NaN.
[[nodiscard]] constexpr float float_from_float16_bits(std::uint16_t half) noexcept {
  const std::uint32_t sign = (std::uint32_t{half} & 0x8000U) << 16U;
  const std::uint32_t exponent = (std::uint32_t{half} >> 10U) & 0x1FU;
  std::uint32_t mantissa = std::uint32_t{half} & 0x3FFU;
  std::uint32_t bits = 0U;
  if (exponent == 0x1FU) {  // inf / NaN
    bits = sign | 0x7F800000U | (mantissa << 13U);
  } else if (exponent != 0U) {  // normal: rebias 15 -> 127
    bits = sign | ((exponent + 112U) << 23U) | (mantissa << 13U);
  } else if (mantissa == 0U) {  // signed zero
    bits = sign;
  } else {
    // Subnormal half m * 2^-24: normalise so the leading one is at bit 10, lowering the exponent
    // from that of 2^-14 by one per shift.
    std::uint32_t float_exponent = 127U - 14U;
    while ((mantissa & 0x400U) == 0U) {
      mantissa <<= 1U;
      --float_exponent;
    }
    bits = sign | (float_exponent << 23U) | ((mantissa & 0x3FFU) << 13U);
  }
  return std::bit_cast<float>(bits);
}

}  // namespace windhover::dronecan
