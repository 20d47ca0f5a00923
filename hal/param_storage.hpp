// HAL contract: non-volatile storage of one parameter record (docs/parameters.md, "Storage").
// The record is opaque bytes here (its format, version and CRC are firmware/app/param_record.hpp);
// the storage only has to keep the last complete save whole:
//   load(buffer, size)  the record last saved, into buffer; its size in `size`
//   save(record)        replaces it; a save cut short (power, a kill) leaves the old record or the
//                       new one, never a mix
//   erase()             removes it: load() then answers kEmpty (the defaults apply on the next boot)
// Implementations: hal/linux/file_param_storage (a file replaced atomically), hal/memory (tests).
// A flash board would keep two sectors and write the one not holding the newest record.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

namespace windhover::hal {

enum class StorageResult : std::uint8_t {
  kOk = 0,
  kEmpty,     // nothing stored (never saved, or erased)
  kTooLarge,  // the stored record does not fit the buffer (load), or the record the storage (save)
  kIoError,   // the medium refused (the implementation says why, e.g. errno)
};

[[nodiscard]] inline const char* to_string(StorageResult r) {
  switch (r) {
    case StorageResult::kOk:
      return "ok";
    case StorageResult::kEmpty:
      return "nothing stored";
    case StorageResult::kTooLarge:
      return "too large";
    case StorageResult::kIoError:
      return "i/o error";
  }
  return "?";
}

template <typename S>
concept ParamStorage = requires(S& s, std::span<std::uint8_t> buffer, std::span<const std::uint8_t> record,
                                std::size_t& size) {
  { s.load(buffer, size) } -> std::same_as<StorageResult>;
  { s.save(record) } -> std::same_as<StorageResult>;
  { s.erase() } -> std::same_as<StorageResult>;
};

}  // namespace windhover::hal
