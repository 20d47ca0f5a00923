// A fixed-capacity array with a run-time length: the C++ shape of a DSDL dynamic array
// `T[<=N]` (spec section 3.3 "Array types"). No heap; storage is inline.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <type_traits>

namespace windhover::dronecan {

template <typename T, std::size_t kCapacity>
class BoundedArray {
 public:
  static_assert(kCapacity > 0U, "a DSDL dynamic array holds at least one element");

  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return kCapacity; }
  [[nodiscard]] constexpr std::size_t size() const noexcept { return size_; }
  [[nodiscard]] constexpr bool empty() const noexcept { return size_ == 0U; }
  [[nodiscard]] constexpr bool full() const noexcept { return size_ == kCapacity; }

  constexpr void clear() noexcept { size_ = 0U; }

  /// Appends `value`; false (and nothing changes) when full.
  constexpr bool push_back(const T& value) noexcept {
    if (size_ == kCapacity) {
      return false;
    }
    items_[size_] = value;
    ++size_;
    return true;
  }

  /// Sets the length; new elements are value-initialised. false (unchanged) if above capacity.
  constexpr bool resize(std::size_t new_size) noexcept {
    if (new_size > kCapacity) {
      return false;
    }
    for (std::size_t i = size_; i < new_size; ++i) {
      items_[i] = T{};
    }
    size_ = new_size;
    return true;
  }

  /// Replaces the contents with `values`; false (unchanged) if they do not fit. (Char arrays
  /// take text instead, below.)
  constexpr bool assign(std::span<const T> values) noexcept requires(!std::is_same_v<T, char>) {
    if (values.size() > kCapacity) {
      return false;
    }
    std::copy(values.begin(), values.end(), items_.begin());
    size_ = values.size();
    return true;
  }

  /// Replaces the contents with the characters of `text` (char arrays only, e.g. a node name).
  constexpr bool assign(std::string_view text) noexcept requires std::is_same_v<T, char> {
    if (text.size() > kCapacity) {
      return false;
    }
    std::copy(text.begin(), text.end(), items_.begin());
    size_ = text.size();
    return true;
  }

  /// The contents as text (char arrays only).
  [[nodiscard]] constexpr std::string_view view() const noexcept requires std::is_same_v<T, char> {
    return std::string_view(items_.data(), size_);
  }

  [[nodiscard]] constexpr T& operator[](std::size_t index) noexcept { return items_[index]; }
  [[nodiscard]] constexpr const T& operator[](std::size_t index) const noexcept { return items_[index]; }
  [[nodiscard]] constexpr std::span<T> span() noexcept { return {items_.data(), size_}; }
  [[nodiscard]] constexpr std::span<const T> span() const noexcept { return {items_.data(), size_}; }
  [[nodiscard]] constexpr T* begin() noexcept { return items_.data(); }
  [[nodiscard]] constexpr T* end() noexcept { return items_.data() + size_; }
  [[nodiscard]] constexpr const T* begin() const noexcept { return items_.data(); }
  [[nodiscard]] constexpr const T* end() const noexcept { return items_.data() + size_; }

  /// Equal when the lengths and the used elements are equal (unused storage is ignored).
  friend constexpr bool operator==(const BoundedArray& a, const BoundedArray& b) noexcept {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  std::array<T, kCapacity> items_{};
  std::size_t size_{0U};
};

}  // namespace windhover::dronecan
