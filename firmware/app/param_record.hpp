// The stored form of a parameter table (docs/parameters.md, "Storage format"): what SAVE writes and
// the board loads at start-up, through a hal::ParamStorage (hal/param_storage.hpp).
//
//   offset  size   field
//   0       4      magic "WHPR"
//   4       2      format version (kParamRecordVersion), little-endian
//   6       2      parameter count
//   8       8      names hash: CRC-64-WE over every name and kind in index order (ParamTable)
//   16      4 * n  the values in index order: float bits (real), uint32 (integer, choice), 0/1 (flag)
//   16+4n   8      CRC-64-WE over every byte before it
// A record from another build (other count or names) is refused, not mapped field by field: an
// index or a meaning may have changed. Every value of an accepted record passes the same checks
// as a set (range, then the whole-configuration validate()), or the record is refused whole.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/app/params.hpp"
#include "firmware/app/record_bytes.hpp"
#include "firmware/protocol/crc.hpp"
#include "hal/param_storage.hpp"

namespace windhover::app {

inline constexpr std::uint16_t kParamRecordVersion = 1;
inline constexpr std::size_t kParamRecordHeaderBytes = 16;
inline constexpr std::size_t kParamRecordCrcBytes = 8;
inline constexpr std::size_t kParamRecordMaxBytes =
    kParamRecordHeaderBytes + 4 * ParamTable::kCapacity + kParamRecordCrcBytes;
inline constexpr std::array<std::uint8_t, 4> kParamRecordMagic{'W', 'H', 'P', 'R'};

[[nodiscard]] constexpr std::size_t param_record_bytes(std::size_t count) {
  return kParamRecordHeaderBytes + 4 * count + kParamRecordCrcBytes;
}

enum class ParamRecordStatus : std::uint8_t {
  kOk = 0,
  kTruncated,           // shorter than its header says (or than a header)
  kOversized,           // longer than its header says
  kNotAParamRecord,     // no magic
  kUnsupportedVersion,  // another format version
  kCrcMismatch,         // corrupted
  kCountMismatch,       // another build: another number of parameters
  kNamesMismatch,       // another build: the same number, other names or kinds
  kValueRejected,       // a value fails the range check or validate() (the issue says which)
};
inline constexpr std::size_t kParamRecordStatusCount = 9;

[[nodiscard]] inline const char* to_string(ParamRecordStatus s) {
  switch (s) {
    case ParamRecordStatus::kOk:
      return "ok";
    case ParamRecordStatus::kTruncated:
      return "truncated (shorter than its header says)";
    case ParamRecordStatus::kOversized:
      return "longer than its header says";
    case ParamRecordStatus::kNotAParamRecord:
      return "not a Windhover parameter file (no WHPR magic)";
    case ParamRecordStatus::kUnsupportedVersion:
      return "written in another format version";
    case ParamRecordStatus::kCrcMismatch:
      return "corrupted (CRC mismatch)";
    case ParamRecordStatus::kCountMismatch:
      return "from another build (another number of parameters)";
    case ParamRecordStatus::kNamesMismatch:
      return "from another build (other parameter names)";
    case ParamRecordStatus::kValueRejected:
      return "holds a value the configuration check refuses";
  }
  return "?";
}

// Records refused, by reason (the board prints them; a test reads them).
struct ParamRecordCounters {
  std::array<std::uint32_t, kParamRecordStatusCount> by_status{};
  void add(ParamRecordStatus s) { ++by_status[static_cast<std::size_t>(s)]; }
  [[nodiscard]] std::uint32_t count(ParamRecordStatus s) const { return by_status[static_cast<std::size_t>(s)]; }
};

// Serialises `set` (normally the table's staged set: what a get shows) into `out`; returns the
// record's size, 0 if `out` is too small.
[[nodiscard]] inline std::size_t encode_param_record(const ParamTable& table, const ParamSet& set,
                                                     std::span<std::uint8_t> out) {
  const std::size_t n = table.size();
  const std::size_t size = param_record_bytes(n);
  if (out.size() < size) {
    return 0;
  }
  for (std::size_t i = 0; i < 4; ++i) {
    out[i] = kParamRecordMagic[i];
  }
  detail::put_le(out, 4, kParamRecordVersion, 2);
  detail::put_le(out, 6, n, 2);
  detail::put_le(out, 8, table.names_hash(), 8);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = ParamTable::read(set, i);
    const std::uint32_t word = table.info(i).kind == ParamKind::kReal
                                   ? std::bit_cast<std::uint32_t>(static_cast<float>(v))
                                   : static_cast<std::uint32_t>(v);
    detail::put_le(out, kParamRecordHeaderBytes + 4 * i, word, 4);
  }
  const std::size_t body = size - kParamRecordCrcBytes;
  detail::put_le(out, body, detail::record_crc(out.first(body)), 8);
  return size;
}

struct ParamRecordResult {
  ParamRecordStatus status{ParamRecordStatus::kOk};
  control::ConfigIssue issue{};  // kValueRejected: which key and why
  [[nodiscard]] bool ok() const { return status == ParamRecordStatus::kOk; }
};

// Decodes and checks a record for `table`; on success `out` holds the set (else it is untouched).
[[nodiscard]] inline ParamRecordResult decode_param_record(const ParamTable& table, std::span<const std::uint8_t> in,
                                                           ParamSet& out) {
  ParamRecordResult r;
  auto fail = [&r](ParamRecordStatus s) {
    r.status = s;
    return r;
  };
  if (in.size() < kParamRecordHeaderBytes + kParamRecordCrcBytes) {
    return fail(in.size() >= 4 && !std::equal(kParamRecordMagic.begin(), kParamRecordMagic.end(), in.begin())
                    ? ParamRecordStatus::kNotAParamRecord
                    : ParamRecordStatus::kTruncated);
  }
  if (!std::equal(kParamRecordMagic.begin(), kParamRecordMagic.end(), in.begin())) {
    return fail(ParamRecordStatus::kNotAParamRecord);
  }
  if (detail::get_le(in, 4, 2) != kParamRecordVersion) {
    return fail(ParamRecordStatus::kUnsupportedVersion);
  }
  const auto count = static_cast<std::size_t>(detail::get_le(in, 6, 2));
  const std::size_t size = param_record_bytes(count);
  if (in.size() < size) {
    return fail(ParamRecordStatus::kTruncated);
  }
  if (in.size() > size) {
    return fail(ParamRecordStatus::kOversized);
  }
  const std::size_t body = size - kParamRecordCrcBytes;
  if (detail::get_le(in, body, 8) != detail::record_crc(in.first(body))) {
    return fail(ParamRecordStatus::kCrcMismatch);
  }
  if (count != table.size()) {
    return fail(ParamRecordStatus::kCountMismatch);
  }
  if (detail::get_le(in, 8, 8) != table.names_hash()) {
    return fail(ParamRecordStatus::kNamesMismatch);
  }
  ParamSet candidate = table.defaults();
  for (std::size_t i = 0; i < count; ++i) {
    const auto word = static_cast<std::uint32_t>(detail::get_le(in, kParamRecordHeaderBytes + 4 * i, 4));
    const ParamInfo& p = table.info(i);
    const double v =
        p.kind == ParamKind::kReal ? static_cast<double>(std::bit_cast<float>(word)) : static_cast<double>(word);
    r.issue = control::check_range(p.key(), v, p.min, p.max);
    if (!r.issue.ok()) {
      return fail(ParamRecordStatus::kValueRejected);
    }
    ParamTable::write(candidate, i, v);
  }
  r.issue = validate(candidate);
  if (!r.issue.ok()) {
    return fail(ParamRecordStatus::kValueRejected);
  }
  out = candidate;
  return r;
}

// ExecuteOpcode on a storage (docs/parameters.md): SAVE writes the values a get shows; ERASE
// removes the stored record (the defaults apply on the next boot; the running values stay).
template <hal::ParamStorage Storage>
[[nodiscard]] hal::StorageResult save_params(const ParamTable& table, Storage& storage) {
  std::array<std::uint8_t, kParamRecordMaxBytes> buffer{};
  const std::size_t n = encode_param_record(table, table.staged(), buffer);
  if (n == 0) {
    return hal::StorageResult::kTooLarge;
  }
  return storage.save(std::span<const std::uint8_t>(buffer.data(), n));
}

struct ParamLoadResult {
  hal::StorageResult storage{hal::StorageResult::kOk};
  ParamRecordResult record{};
  [[nodiscard]] bool applied() const { return storage == hal::StorageResult::kOk && record.ok(); }
};

// At start-up: the stored record into the table when it is whole and for this build; else the
// table keeps its defaults and the result (counted in `counters`) says why.
template <hal::ParamStorage Storage>
ParamLoadResult load_params(ParamTable& table, Storage& storage, ParamRecordCounters& counters) {
  ParamLoadResult r;
  std::array<std::uint8_t, kParamRecordMaxBytes + 1> buffer{};  // one more: an oversized record shows
  std::size_t size = 0;
  r.storage = storage.load(buffer, size);
  if (r.storage != hal::StorageResult::kOk) {
    return r;
  }
  ParamSet set;
  r.record = decode_param_record(table, std::span<const std::uint8_t>(buffer.data(), size), set);
  if (!r.record.ok()) {
    counters.add(r.record.status);
    return r;
  }
  table.replace_at_start(set);
  return r;
}

}  // namespace windhover::app
