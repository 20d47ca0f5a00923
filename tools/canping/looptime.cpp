// windhover-looptime: how well this machine keeps a periodic loop, as the flight loop needs.
//
// Runs a loop on clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) with a fixed period and
// prints the period error and the lateness of each wake-up, plus clock_getres, the cost of
// clock_gettime and the overshoot of a relative 1 ms nanosleep. Made to compare this machine
// with user-mode Linux: tools/vcan-run -- windhover-looptime
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t to_ns(const timespec& t) { return static_cast<std::int64_t>(t.tv_sec) * kNsPerS + t.tv_nsec; }

timespec from_ns(std::int64_t ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / kNsPerS);
  t.tv_nsec = static_cast<long>(ns % kNsPerS);
  return t;
}

std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return to_ns(t);
}

struct Summary {
  double min_us, median_us, p99_us, max_us, mean_us, stddev_us;
};

Summary summarize(std::vector<std::int64_t> ns) {
  std::sort(ns.begin(), ns.end());
  double sum = 0.0;
  for (const auto v : ns) sum += static_cast<double>(v);
  const double mean = sum / static_cast<double>(ns.size());
  double squares = 0.0;
  for (const auto v : ns) squares += (static_cast<double>(v) - mean) * (static_cast<double>(v) - mean);
  const auto at = [&](double fraction) {
    auto index = static_cast<std::size_t>(fraction * static_cast<double>(ns.size()));
    return static_cast<double>(ns[std::min(index, ns.size() - 1)]) / 1000.0;
  };
  return {at(0.0),       at(0.5),
          at(0.99),      static_cast<double>(ns.back()) / 1000.0,
          mean / 1000.0, std::sqrt(squares / static_cast<double>(ns.size())) / 1000.0};
}

void print(const char* what, const Summary& s) {
  std::printf("%-28s min %8.1f  median %8.1f  p99 %8.1f  max %8.1f  mean %8.1f  sd %6.1f\n", what, s.min_us,
              s.median_us, s.p99_us, s.max_us, s.mean_us, s.stddev_us);
}

bool parse_positive(const char* text, long& value) {
  char* end = nullptr;
  errno = 0;
  const long parsed = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || parsed <= 0) return false;
  value = parsed;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  long period_us = 1000;
  long count = 5000;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--period-us") == 0 && has_value && parse_positive(argv[i + 1], period_us)) {
      ++i;
    } else if (std::strcmp(argv[i], "--count") == 0 && has_value && parse_positive(argv[i + 1], count)) {
      ++i;
    } else {
      std::fputs(
          "usage: windhover-looptime [--period-us US (1000)] [--count N (5000)]\n"
          "  Periodic clock_nanosleep(TIMER_ABSTIME) loop on CLOCK_MONOTONIC: prints the\n"
          "  period and lateness of its wake-ups in microseconds.\n",
          stderr);
      return 2;
    }
  }

  timespec resolution{};
  clock_getres(CLOCK_MONOTONIC, &resolution);
  std::printf("CLOCK_MONOTONIC resolution: %ld ns\n", static_cast<long>(to_ns(resolution)));

  // Cost of reading the clock, and whether it ever steps back.
  constexpr int kReads = 100000;
  bool backwards = false;
  const std::int64_t read_start = monotonic_ns();
  std::int64_t previous = read_start;
  for (int i = 0; i < kReads; ++i) {
    const std::int64_t t = monotonic_ns();
    backwards = backwards || t < previous;
    previous = t;
  }
  std::printf("clock_gettime(CLOCK_MONOTONIC): %.0f ns per call, %s\n",
              static_cast<double>(previous - read_start) / kReads,
              backwards ? "WENT BACKWARDS" : "never went backwards");

  // Relative sleeps of 1 ms.
  constexpr int kSleeps = 500;
  std::vector<std::int64_t> overshoot;
  overshoot.reserve(kSleeps);
  for (int i = 0; i < kSleeps; ++i) {
    const timespec one_ms = from_ns(1'000'000);
    const std::int64_t before = monotonic_ns();
    nanosleep(&one_ms, nullptr);
    overshoot.push_back(monotonic_ns() - before - 1'000'000);
  }

  // The periodic loop.
  const std::int64_t period_ns = period_us * 1000;
  std::vector<std::int64_t> periods;
  std::vector<std::int64_t> lateness;
  periods.reserve(static_cast<std::size_t>(count));
  lateness.reserve(static_cast<std::size_t>(count));
  long missed = 0;
  std::int64_t target = monotonic_ns() + period_ns;
  std::int64_t last_wake = 0;
  for (long i = 0; i <= count; ++i) {
    const timespec wake = from_ns(target);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
    }
    const std::int64_t now = monotonic_ns();
    if (i > 0) {  // the first wake-up has no period before it
      periods.push_back(now - last_wake);
      lateness.push_back(now - target);
      if (now - target > period_ns) ++missed;
    }
    last_wake = now;
    target += period_ns;
    if (target < now) target = now + period_ns - (now - target) % period_ns;  // skip missed ticks
  }

  std::printf("periodic loop: %ld periods of %ld us (all figures in us)\n", count, period_us);
  print("  period", summarize(periods));
  print("  wake-up lateness", summarize(lateness));
  std::printf("  late by more than a period: %ld\n", missed);
  print("nanosleep(1 ms) overshoot", summarize(overshoot));
  return 0;
}
