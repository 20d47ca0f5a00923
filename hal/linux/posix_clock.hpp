// The HAL clock on Linux: CLOCK_MONOTONIC, and clock_nanosleep(TIMER_ABSTIME) for absolute
// deadlines (no drift from summing relative sleeps; EINTR resumes towards the same deadline).
#pragma once

#include <cerrno>
#include <cstdint>
#include <ctime>

namespace windhover::hal::posix {

class MonotonicClock {
 public:
  [[nodiscard]] std::uint64_t now_ns() const {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
  }

  void sleep_until_ns(std::uint64_t deadline_ns) const {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000ULL);
    ts.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000ULL);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
};

}  // namespace windhover::hal::posix
