// CRCs of DroneCAN (UAVCAN v0): the CRC-16 that protects multi-frame transfers and the CRC-64-WE
// that data type signatures are made of. Header-only and constexpr so seeds are compile-time
// constants (static_assert-able) and the library needs no tables in RAM.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace windhover::dronecan {

// ---- CRC-16-CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor (docs/dronecan.md,
// "CRC seed"; UAVCAN v0 spec section 4.2.4 "Transfer CRC").

inline constexpr std::uint16_t kCrc16Initial = 0xFFFFU;

/// Feeds one byte into a running CRC-16-CCITT-FALSE.
[[nodiscard]] constexpr std::uint16_t crc16_add(std::uint16_t crc, std::uint8_t byte) noexcept {
  auto value = static_cast<std::uint16_t>(crc ^ static_cast<std::uint16_t>(byte << 8U));
  for (int bit = 0; bit < 8; ++bit) {
    const bool top_bit_set = (value & 0x8000U) != 0U;
    value = static_cast<std::uint16_t>(value << 1U);
    if (top_bit_set) {
      value = static_cast<std::uint16_t>(value ^ 0x1021U);
    }
  }
  return value;
}

/// Feeds a byte sequence into a running CRC-16-CCITT-FALSE.
[[nodiscard]] constexpr std::uint16_t crc16_add(std::uint16_t crc, std::span<const std::uint8_t> bytes) noexcept {
  for (const std::uint8_t byte : bytes) {
    crc = crc16_add(crc, byte);
  }
  return crc;
}

/// The CRC seed of a data type: CRC-16-CCITT-FALSE over the 8 little-endian bytes of its data type
/// signature. The transfer CRC of a multi-frame transfer carries on from it over the payload
/// (docs/dronecan.md "CRC seed").
[[nodiscard]] constexpr std::uint16_t transfer_crc_seed(std::uint64_t signature) noexcept {
  std::uint16_t crc = kCrc16Initial;
  for (unsigned byte_index = 0; byte_index < 8U; ++byte_index) {
    crc = crc16_add(crc, static_cast<std::uint8_t>(signature >> (8U * byte_index)));
  }
  return crc;
}

/// The transfer CRC of a multi-frame transfer of a type with `signature` carrying `payload`.
[[nodiscard]] constexpr std::uint16_t transfer_crc(std::uint64_t signature,
                                                   std::span<const std::uint8_t> payload) noexcept {
  return crc16_add(transfer_crc_seed(signature), payload);
}

// ---- CRC-64-WE: poly 0x42F0E1EBA9EA3693, init and final xor all ones, no reflection. DSDL
// signatures are this CRC over the normalized definition text, then extended with the signatures
// of nested types (UAVCAN v0 spec section 3.4 "Signature"; tools/candump/dsdl_signature.hpp).

class Crc64We {
 public:
  static constexpr std::uint64_t kPolynomial = 0x42F0E1EBA9EA3693ULL;
  static constexpr std::uint64_t kMask = 0xFFFFFFFFFFFFFFFFULL;

  /// A fresh CRC (nothing fed yet).
  constexpr Crc64We() noexcept = default;

  /// A CRC that continues from a finished value, as signature extension does: feeding more bytes
  /// into `Crc64We::extending(v)` gives the CRC of (whatever produced v) followed by those bytes.
  [[nodiscard]] static constexpr Crc64We extending(std::uint64_t finished_value) noexcept {
    Crc64We crc;
    crc.register_ = finished_value ^ kMask;
    return crc;
  }

  constexpr void add(std::uint8_t byte) noexcept {
    register_ ^= static_cast<std::uint64_t>(byte) << 56U;
    for (int bit = 0; bit < 8; ++bit) {
      const bool top_bit_set = (register_ & (1ULL << 63U)) != 0U;
      register_ <<= 1U;
      if (top_bit_set) {
        register_ ^= kPolynomial;
      }
    }
  }

  constexpr void add(std::span<const std::uint8_t> bytes) noexcept {
    for (const std::uint8_t byte : bytes) {
      add(byte);
    }
  }

  /// Feeds the 8 little-endian bytes of `value` (how signatures are folded into each other).
  constexpr void add_u64_le(std::uint64_t value) noexcept {
    for (unsigned byte_index = 0; byte_index < 8U; ++byte_index) {
      add(static_cast<std::uint8_t>(value >> (8U * byte_index)));
    }
  }

  [[nodiscard]] constexpr std::uint64_t value() const noexcept { return register_ ^ kMask; }

 private:
  std::uint64_t register_{kMask};
};

}  // namespace windhover::dronecan
