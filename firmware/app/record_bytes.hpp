// The byte helpers of the persisted records (the parameter record, param_record.hpp, and the
// allocator's table, dna_table.hpp): little-endian fields at an offset and the record's CRC-64-WE.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/protocol/crc.hpp"

namespace windhover::app::detail {

inline void put_le(std::span<std::uint8_t> out, std::size_t at, std::uint64_t v, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) {
    out[at + i] = static_cast<std::uint8_t>(v >> (8U * i));
  }
}
[[nodiscard]] inline std::uint64_t get_le(std::span<const std::uint8_t> in, std::size_t at, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) {
    v |= static_cast<std::uint64_t>(in[at + i]) << (8U * i);
  }
  return v;
}
[[nodiscard]] inline std::uint64_t record_crc(std::span<const std::uint8_t> bytes) {
  dronecan::Crc64We crc;
  crc.add(bytes);
  return crc.value();
}

}  // namespace windhover::app::detail
