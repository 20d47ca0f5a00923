// Loop timing: per-step execution time and period error (how late each step started against its
// absolute deadline), with min, mean, max, a histogram and percentiles from it, the overrun count
// and a rate-window check. Fixed size, no allocation: it runs inside the loop on every board.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

namespace windhover::app {

// Histogram with geometric bins, 8 per octave (a bin is at most 9% wide), from 1 ns to 4.3 s.
// Bin of v: for v < 8, v itself; else (floor(log2 v) - 2) * 8 + the next 3 bits of v.
class TimeHistogram {
 public:
  static constexpr std::size_t kBins = 8 + 30 * 8;

  void add(std::uint64_t v_ns) {
    ++bins_[bin_of(v_ns)];
    ++count_;
  }
  void clear() {
    bins_.fill(0);
    count_ = 0;
  }
  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] const std::array<std::uint32_t, kBins>& bins() const { return bins_; }

  // Upper edge of the bin holding the q-quantile (q in [0, 1]): at most 9% above the true value.
  [[nodiscard]] std::uint64_t quantile_ns(double q) const {
    if (count_ == 0) {
      return 0;
    }
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += bins_[b];
      if (seen > rank) {
        return bin_upper_ns(b);
      }
    }
    return bin_upper_ns(kBins - 1);
  }

  [[nodiscard]] static std::size_t bin_of(std::uint64_t v) {
    if (v < 8) {
      return static_cast<std::size_t>(v);
    }
    const int msb = 63 - __builtin_clzll(v);
    if (msb >= 32) {
      return kBins - 1;
    }
    const auto mantissa = static_cast<std::size_t>((v >> (msb - 3)) & 7U);
    return static_cast<std::size_t>(msb - 3 + 1) * 8 + mantissa;
  }
  [[nodiscard]] static std::uint64_t bin_upper_ns(std::size_t b) {
    if (b < 8) {
      return b;
    }
    const std::size_t octave = b / 8 - 1 + 3;  // msb of the bin's values
    const std::uint64_t mantissa = b % 8;
    return ((8U + mantissa + 1U) << (octave - 3)) - 1U;
  }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_{0};
};

struct TimingStats {
  std::uint64_t count{0};
  std::uint64_t min_ns{std::numeric_limits<std::uint64_t>::max()};
  std::uint64_t max_ns{0};
  std::uint64_t sum_ns{0};  // integer: no double arithmetic on the flight CPU (584 years to overflow)
  TimeHistogram histogram{};

  void add(std::uint64_t v_ns) {
    ++count;
    min_ns = std::min(min_ns, v_ns);
    max_ns = std::max(max_ns, v_ns);
    sum_ns += v_ns;
    histogram.add(v_ns);
  }
  [[nodiscard]] double mean_ns() const {
    return count > 0 ? static_cast<double>(sum_ns) / static_cast<double>(count) : 0.0;
  }
};

class LoopSupervisor {
 public:
  // period_ns: the configured period; window_steps: the rate window (one second of steps).
  void configure(std::uint64_t period_ns) {
    period_ns_ = period_ns;
    window_expected_ = 1'000'000'000ULL / period_ns;
    reset();
  }
  void reset() {
    execution_ = TimingStats{};
    period_error_ = TimingStats{};
    overruns_ = 0;
    window_start_ns_ = 0;
    window_steps_ = 0;
    windows_ = 0;
    rate_violations_ = 0;
  }

  // deadline_ns: when the step should have started; start_ns / end_ns: when it did and ended.
  void record(std::uint64_t deadline_ns, std::uint64_t start_ns, std::uint64_t end_ns) {
    const std::uint64_t late_ns = start_ns > deadline_ns ? start_ns - deadline_ns : 0;
    const std::uint64_t exec_ns = end_ns > start_ns ? end_ns - start_ns : 0;
    period_error_.add(late_ns);
    execution_.add(exec_ns);
    if (exec_ns > period_ns_ || late_ns > period_ns_) {
      ++overruns_;  // the step ran into the next period
    }
    // Rate window: the steps counted in each second of the clock must be the rate, within 1%.
    if (window_steps_ == 0) {
      window_start_ns_ = start_ns;
    }
    ++window_steps_;
    if (start_ns - window_start_ns_ >= 1'000'000'000ULL) {
      const std::uint64_t counted = window_steps_ - 1;  // this step opens the next window
      const std::uint64_t tolerance = std::max<std::uint64_t>(1, window_expected_ / 100);
      if (counted + tolerance < window_expected_ || counted > window_expected_ + tolerance) {
        ++rate_violations_;
      }
      ++windows_;
      window_start_ns_ = start_ns;
      window_steps_ = 1;
    }
  }

  [[nodiscard]] const TimingStats& execution() const { return execution_; }
  [[nodiscard]] const TimingStats& period_error() const { return period_error_; }
  [[nodiscard]] std::uint64_t overruns() const { return overruns_; }
  [[nodiscard]] std::uint64_t rate_windows() const { return windows_; }
  [[nodiscard]] std::uint64_t rate_violations() const { return rate_violations_; }
  [[nodiscard]] std::uint64_t period_ns() const { return period_ns_; }

 private:
  std::uint64_t period_ns_{1'000'000};
  std::uint64_t window_expected_{1000};
  TimingStats execution_{};
  TimingStats period_error_{};
  std::uint64_t overruns_{0};
  std::uint64_t window_start_ns_{0};
  std::uint64_t window_steps_{0};
  std::uint64_t windows_{0};
  std::uint64_t rate_violations_{0};
};

}  // namespace windhover::app
