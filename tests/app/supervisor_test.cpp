#include "firmware/app/loop_supervisor.hpp"

#include <gtest/gtest.h>

#include <random>

namespace windhover::app {
namespace {

TEST(TimeHistogram, QuantilesAreWithinOneBinOfTheTruth) {
  TimeHistogram h;
  std::vector<std::uint64_t> values;
  std::mt19937_64 rng(3);
  std::lognormal_distribution<double> dist(10.0, 1.0);
  for (int i = 0; i < 100000; ++i) {
    const auto v = static_cast<std::uint64_t>(dist(rng));
    values.push_back(v);
    h.add(v);
  }
  std::sort(values.begin(), values.end());
  for (double q : {0.5, 0.9, 0.99}) {
    const auto truth =
        static_cast<double>(values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))]);
    const auto est = static_cast<double>(h.quantile_ns(q));
    EXPECT_GE(est, truth) << q;
    EXPECT_LE(est, truth * 1.13 + 1.0) << q;  // bins are at most 1/8 octave (9%) wide
  }
}

TEST(TimeHistogram, BinEdgesAreConsistent) {
  for (std::uint64_t v : {0ULL, 7ULL, 8ULL, 15ULL, 16ULL, 17ULL, 1000ULL, 123456ULL, 4000000000ULL}) {
    const std::size_t b = TimeHistogram::bin_of(v);
    EXPECT_LE(v, TimeHistogram::bin_upper_ns(b)) << v;
    if (b > 0) {
      EXPECT_GT(v, TimeHistogram::bin_upper_ns(b - 1)) << v;
    }
  }
}

TEST(LoopSupervisor, CountsOverrunsAndRateViolations) {
  LoopSupervisor s;
  s.configure(1'000'000);  // 1 kHz
  std::uint64_t t = 0;
  for (int i = 0; i < 3000; ++i) {  // three seconds on time, 10 us of work
    s.record(t, t + 20'000, t + 30'000);
    t += 1'000'000;
  }
  EXPECT_EQ(s.overruns(), 0U);
  EXPECT_EQ(s.rate_violations(), 0U);
  EXPECT_EQ(s.period_error().max_ns, 20'000U);
  EXPECT_NEAR(s.execution().mean_ns(), 10'000.0, 1e-6);
  // One step that runs for 1.5 periods, then more than a second at 90% of the rate.
  s.record(t, t, t + 1'500'000);
  t += 2'000'000;
  for (int i = 0; i < 1000; ++i) {
    s.record(t, t, t + 10'000);
    t += 1'111'111;
  }
  EXPECT_EQ(s.overruns(), 1U);
  EXPECT_EQ(s.rate_violations(), 1U);
  EXPECT_EQ(s.rate_windows(), 4U);
}

}  // namespace
}  // namespace windhover::app
