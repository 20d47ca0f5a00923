// The dynamic node ID allocator's table (docs/dna.md): which unique_id got which node ID, fixed
// size, no allocation; and its stored form, in the style of the parameter record
// (param_record.hpp), through a hal::ParamStorage (hal/param_storage.hpp).
//
//   offset  size    field
//   0       4       magic "WHDN"
//   4       2       format version (kDnaRecordVersion), little-endian
//   6       2       entry count n (0 .. kDnaTableCapacity)
//   8       17 * n  the entries in the order they were allocated: unique_id (16 bytes), node ID (1 byte)
//   8+17n   8       CRC-64-WE over every byte before it
// A record is accepted whole or not at all: every node ID 1..125, every unique_id defined (not all
// zeros), no unique_id and no node ID twice.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "firmware/app/node_unique_id.hpp"
#include "firmware/app/record_bytes.hpp"
#include "firmware/protocol/crc.hpp"
#include "hal/param_storage.hpp"

namespace windhover::app {

// Node IDs an allocator hands out: 1..125 (uavcan.protocol.dynamic_node_id.Allocation: 126 and
// 127 are kept for network maintenance tools). The table holds at most one entry per such ID.
inline constexpr std::uint8_t kDnaMaxNodeId = 125;
inline constexpr std::size_t kDnaTableCapacity = kDnaMaxNodeId;

struct DnaEntry {
  UniqueId unique_id{};
  std::uint8_t node_id{0};
  friend constexpr bool operator==(const DnaEntry&, const DnaEntry&) = default;
};

class DnaTable {
 public:
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool full() const { return size_ == kDnaTableCapacity; }
  [[nodiscard]] const DnaEntry& entry(std::size_t i) const { return entries_[i]; }
  void clear() { size_ = 0; }

  [[nodiscard]] std::optional<std::uint8_t> node_id_of(const UniqueId& id) const {
    for (std::size_t i = 0; i < size_; ++i) {
      if (entries_[i].unique_id == id) {
        return entries_[i].node_id;
      }
    }
    return std::nullopt;
  }
  [[nodiscard]] bool holds_node_id(std::uint8_t node_id) const {
    for (std::size_t i = 0; i < size_; ++i) {
      if (entries_[i].node_id == node_id) {
        return true;
      }
    }
    return false;
  }
  // False (and nothing changes) when full, when either key is already there, or when the entry
  // is not valid (node ID outside 1..125, undefined unique_id).
  bool add(const DnaEntry& e) {
    if (full() || e.node_id == 0 || e.node_id > kDnaMaxNodeId || !is_defined(e.unique_id) || node_id_of(e.unique_id) ||
        holds_node_id(e.node_id)) {
      return false;
    }
    entries_[size_++] = e;
    return true;
  }
  friend bool operator==(const DnaTable& a, const DnaTable& b) {
    return a.size_ == b.size_ &&
           std::equal(a.entries_.begin(), a.entries_.begin() + static_cast<std::ptrdiff_t>(a.size_),
                      b.entries_.begin());
  }

 private:
  std::array<DnaEntry, kDnaTableCapacity> entries_{};
  std::size_t size_{0};
};

// ---- The stored form.
inline constexpr std::uint16_t kDnaRecordVersion = 1;
inline constexpr std::size_t kDnaRecordHeaderBytes = 8;
inline constexpr std::size_t kDnaRecordEntryBytes = kUniqueIdBytes + 1;
inline constexpr std::size_t kDnaRecordCrcBytes = 8;
inline constexpr std::array<std::uint8_t, 4> kDnaRecordMagic{'W', 'H', 'D', 'N'};

[[nodiscard]] constexpr std::size_t dna_record_bytes(std::size_t count) {
  return kDnaRecordHeaderBytes + kDnaRecordEntryBytes * count + kDnaRecordCrcBytes;
}
inline constexpr std::size_t kDnaRecordMaxBytes = dna_record_bytes(kDnaTableCapacity);

enum class DnaRecordStatus : std::uint8_t {
  kOk = 0,
  kTruncated,           // shorter than its header says (or than a header)
  kOversized,           // longer than its header says
  kNotADnaRecord,       // no magic
  kUnsupportedVersion,  // another format version
  kCrcMismatch,         // corrupted
  kTooManyEntries,      // a count above the table's capacity
  kBadEntry,            // a node ID outside 1..125, an undefined unique_id, or a key twice
};

[[nodiscard]] inline const char* to_string(DnaRecordStatus s) {
  switch (s) {
    case DnaRecordStatus::kOk:
      return "ok";
    case DnaRecordStatus::kTruncated:
      return "truncated (shorter than its header says)";
    case DnaRecordStatus::kOversized:
      return "longer than its header says";
    case DnaRecordStatus::kNotADnaRecord:
      return "not a Windhover allocation table (no WHDN magic)";
    case DnaRecordStatus::kUnsupportedVersion:
      return "written in another format version";
    case DnaRecordStatus::kCrcMismatch:
      return "corrupted (CRC mismatch)";
    case DnaRecordStatus::kTooManyEntries:
      return "holding more entries than a table can (125)";
    case DnaRecordStatus::kBadEntry:
      return "holding an invalid entry (node ID outside 1..125, all-zero unique_id, or one twice)";
  }
  return "?";
}

// Serialises `table` into `out`; returns the record's size, 0 if `out` is too small.
[[nodiscard]] inline std::size_t encode_dna_record(const DnaTable& table, std::span<std::uint8_t> out) {
  const std::size_t n = table.size();
  const std::size_t size = dna_record_bytes(n);
  if (out.size() < size) {
    return 0;
  }
  std::copy(kDnaRecordMagic.begin(), kDnaRecordMagic.end(), out.begin());
  detail::put_le(out, 4, kDnaRecordVersion, 2);
  detail::put_le(out, 6, n, 2);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t at = kDnaRecordHeaderBytes + kDnaRecordEntryBytes * i;
    std::copy(table.entry(i).unique_id.begin(), table.entry(i).unique_id.end(),
              out.begin() + static_cast<std::ptrdiff_t>(at));
    out[at + kUniqueIdBytes] = table.entry(i).node_id;
  }
  const std::size_t body = size - kDnaRecordCrcBytes;
  detail::put_le(out, body, detail::record_crc(out.first(body)), 8);
  return size;
}

// Decodes and checks a record; on success `out` holds the table (else it is untouched).
[[nodiscard]] inline DnaRecordStatus decode_dna_record(std::span<const std::uint8_t> in, DnaTable& out) {
  const bool magic = in.size() >= 4 && std::equal(kDnaRecordMagic.begin(), kDnaRecordMagic.end(), in.begin());
  if (in.size() < kDnaRecordHeaderBytes + kDnaRecordCrcBytes) {
    return in.size() >= 4 && !magic ? DnaRecordStatus::kNotADnaRecord : DnaRecordStatus::kTruncated;
  }
  if (!magic) {
    return DnaRecordStatus::kNotADnaRecord;
  }
  if (detail::get_le(in, 4, 2) != kDnaRecordVersion) {
    return DnaRecordStatus::kUnsupportedVersion;
  }
  const auto count = static_cast<std::size_t>(detail::get_le(in, 6, 2));
  const std::size_t size = dna_record_bytes(count);
  if (in.size() < size) {
    return DnaRecordStatus::kTruncated;
  }
  if (in.size() > size) {
    return DnaRecordStatus::kOversized;
  }
  const std::size_t body = size - kDnaRecordCrcBytes;
  if (detail::get_le(in, body, 8) != detail::record_crc(in.first(body))) {
    return DnaRecordStatus::kCrcMismatch;
  }
  if (count > kDnaTableCapacity) {
    return DnaRecordStatus::kTooManyEntries;
  }
  DnaTable candidate;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t at = kDnaRecordHeaderBytes + kDnaRecordEntryBytes * i;
    DnaEntry e;
    std::copy_n(in.begin() + static_cast<std::ptrdiff_t>(at), kUniqueIdBytes, e.unique_id.begin());
    e.node_id = in[at + kUniqueIdBytes];
    if (!candidate.add(e)) {
      return DnaRecordStatus::kBadEntry;
    }
  }
  out = candidate;
  return DnaRecordStatus::kOk;
}

template <hal::ParamStorage Storage>
[[nodiscard]] hal::StorageResult save_dna_table(const DnaTable& table, Storage& storage) {
  std::array<std::uint8_t, kDnaRecordMaxBytes> buffer{};
  const std::size_t n = encode_dna_record(table, buffer);
  if (n == 0) {
    return hal::StorageResult::kTooLarge;
  }
  return storage.save(std::span<const std::uint8_t>(buffer.data(), n));
}

struct DnaLoadResult {
  hal::StorageResult storage{hal::StorageResult::kOk};
  DnaRecordStatus record{DnaRecordStatus::kOk};
  [[nodiscard]] bool applied() const { return storage == hal::StorageResult::kOk && record == DnaRecordStatus::kOk; }
};

// At start-up: the stored table into `out` when it is whole; else `out` is left empty and the
// result says why (nothing stored, the medium refused, or what is wrong with the record).
template <hal::ParamStorage Storage>
DnaLoadResult load_dna_table(DnaTable& out, Storage& storage) {
  DnaLoadResult r;
  out.clear();
  std::array<std::uint8_t, kDnaRecordMaxBytes + 1> buffer{};  // one more: an oversized record shows
  std::size_t size = 0;
  r.storage = storage.load(buffer, size);
  if (r.storage == hal::StorageResult::kTooLarge) {
    r.storage = hal::StorageResult::kOk;
    r.record = DnaRecordStatus::kOversized;
    return r;
  }
  if (r.storage != hal::StorageResult::kOk) {
    return r;
  }
  r.record = decode_dna_record(std::span<const std::uint8_t>(buffer.data(), size), out);
  return r;
}

}  // namespace windhover::app
