// hal::ParamStorage (hal/param_storage.hpp) in memory, for tests: a fixed buffer, with a switch
// that makes the next calls fail as a broken medium would.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/param_storage.hpp"

namespace windhover::hal::memory {

template <std::size_t kCapacity = 4096>
class MemoryParamStorage {
 public:
  StorageResult load(std::span<std::uint8_t> buffer, std::size_t& size) {
    if (fail_) {
      return StorageResult::kIoError;
    }
    if (!has_) {
      return StorageResult::kEmpty;
    }
    if (size_ > buffer.size()) {
      return StorageResult::kTooLarge;
    }
    std::copy_n(data_.begin(), size_, buffer.begin());
    size = size_;
    return StorageResult::kOk;
  }
  StorageResult save(std::span<const std::uint8_t> record) {
    if (fail_) {
      return StorageResult::kIoError;
    }
    if (record.size() > kCapacity) {
      return StorageResult::kTooLarge;
    }
    std::copy(record.begin(), record.end(), data_.begin());
    size_ = record.size();
    has_ = true;
    ++saves_;
    return StorageResult::kOk;
  }
  StorageResult erase() {
    if (fail_) {
      return StorageResult::kIoError;
    }
    has_ = false;
    size_ = 0;
    ++erases_;
    return StorageResult::kOk;
  }

  // Test side.
  void set_failing(bool fail) { fail_ = fail; }
  [[nodiscard]] bool has_record() const { return has_; }
  [[nodiscard]] std::span<std::uint8_t> bytes() { return {data_.data(), size_}; }
  [[nodiscard]] std::uint32_t saves() const { return saves_; }
  [[nodiscard]] std::uint32_t erases() const { return erases_; }

 private:
  std::array<std::uint8_t, kCapacity> data_{};
  std::size_t size_{0};
  bool has_{false};
  bool fail_{false};
  std::uint32_t saves_{0};
  std::uint32_t erases_{0};
};
static_assert(ParamStorage<MemoryParamStorage<>>);

}  // namespace windhover::hal::memory
