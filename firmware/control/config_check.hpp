// Validation of configuration values, shared by the firmware (compiled-in parameters are
// checked at start-up) and the SIL config loader (which adds unknown-key and type checks).
// Every check reports the key, the value and the allowed range, without allocating.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

namespace windhover::control {

struct ConfigIssue {
  static constexpr std::size_t kKeyCapacity = 64;

  char key[kKeyCapacity]{};  // empty: no issue. Copied, so keys built in a buffer stay valid.
  double value{0.0};
  double min{0.0};
  double max{0.0};
  const char* reason{nullptr};  // set for cross-field checks, e.g. "must be below rotor_speed_max_rad_s"

  [[nodiscard]] bool ok() const { return key[0] == '\0'; }

  [[nodiscard]] static ConfigIssue make(const char* key_name, double value, double min, double max,
                                        const char* reason = nullptr) {
    ConfigIssue issue;
    std::size_t n = 0;
    for (; key_name[n] != '\0' && n + 1 < kKeyCapacity; ++n) {
      issue.key[n] = key_name[n];
    }
    issue.key[n] = '\0';
    issue.value = value;
    issue.min = min;
    issue.max = max;
    issue.reason = reason;
    return issue;
  }
};

// Checks one value against [min, max]; NaN and Inf always fail.
[[nodiscard]] inline ConfigIssue check_range(const char* key, double value, double min, double max) {
  if (!std::isfinite(value) || value < min || value > max) {
    return ConfigIssue::make(key, value, min, max);
  }
  return ConfigIssue{};
}

// Visitor for the for_each_*_field() lists: records the first number outside its range and
// ignores choice and flag fields (their values are valid by construction).
struct RangeCheckVisitor {
  ConfigIssue* first;

  template <typename Number>
  void operator()(const char* key, const Number& value, double min, double max) const {
    if constexpr (std::is_same_v<Number, float>) {
      check_float(key, value, min, max);
    } else {
      check(key, static_cast<double>(value), min, max);
    }
  }
  // A float field cannot hold every bound its list gives: 1e-6 is stored as 9.99999997e-07. The
  // float nearest a bound is that bound, or a documented minimum set from a file or over the bus
  // would be refused by the check that documents it.
  [[gnu::noinline]] void check_float(const char* key, float value, double min, double max) const {
    const double low = std::min(min, static_cast<double>(static_cast<float>(min)));
    const double high = std::max(max, static_cast<double>(static_cast<float>(max)));
    if (first->ok() && !check_range(key, static_cast<double>(value), low, high).ok()) {
      *first = ConfigIssue::make(key, static_cast<double>(value), min, max);  // the list's range
    }
  }
  // Out of line: inlined into every field of every list, the comparison and the issue's
  // construction were 19 KiB of the stm32h743 image's flash for four lists.
  [[gnu::noinline]] void check(const char* key, double value, double min, double max) const {
    if (first->ok()) {
      *first = check_range(key, value, min, max);
    }
  }
  template <typename Choice, typename Names>
  void operator()(const char* /*key*/, const Choice& /*value*/, const Names& /*names*/) const {}
  void operator()(const char* /*key*/, const bool& /*value*/) const {}
};

// Walks a for_each_*_field() list and returns the first value outside its range.
template <typename Params, typename ForEach>
[[nodiscard]] ConfigIssue check_fields(const Params& params, ForEach&& for_each) {
  ConfigIssue first{};
  Params copy = params;  // the lists take a mutable reference; checking must not modify
  for_each(copy, RangeCheckVisitor{&first});
  return first;
}

}  // namespace windhover::control
