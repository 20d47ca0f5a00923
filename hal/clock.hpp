// HAL contract: a monotonic clock and waiting for an absolute deadline.
#pragma once

#include <concepts>
#include <cstdint>

namespace windhover::hal {

// now_ns(): monotonic nanoseconds since an arbitrary epoch (never goes back).
// sleep_until_ns(t): returns at or after t (absolute), immediately if t has passed.
template <typename C>
concept MonotonicClock = requires(C& clock, std::uint64_t deadline_ns) {
  { clock.now_ns() } -> std::same_as<std::uint64_t>;
  { clock.sleep_until_ns(deadline_ns) } -> std::same_as<void>;
};

}  // namespace windhover::hal
