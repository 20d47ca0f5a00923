// The safety rule in time, through the whole flight loop, at state rates below the loop rate:
// a 1 kHz loop (stale limit 3 periods = 3 ms) fed states at 1, 0.5, 0.4 and 0.34 times its rate,
// good until the last good state at t_g = 50 ms after arming, then all bad, alternating or a
// burst. Each case names its outcome and, when it fails safe, the time from t_g to the failsafe.
// (firmware/app/safety.hpp; docs/flight-loop.md.)
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

#include "loop_fixture.hpp"

namespace windhover::app {
namespace {

enum class Pattern : std::uint8_t { kNone, kAllBad, kAlternating, kBurst };

struct StreamCase {
  const char* name;
  std::uint64_t state_hz;
  Pattern pattern;
  std::uint64_t burst;  // bad states in the burst (kBurst only)
  bool fails_safe;
  std::uint64_t failsafe_after_us;  // from the last good state's time to the failsafe step
};

using testing::LoopTest;

constexpr std::uint64_t kLastGoodUs = 50'000;  // every state rate below divides it

// Expected times: the failsafe step is the first 1 ms tick more than 3 ms after t_g whose sample
// is not a new valid one (4 ms), or the tick that sees the third bad state in a row, whichever
// comes first (3 ms at the loop's own rate). Never later than the limit plus one period.
constexpr StreamCase kCases[] = {
    {"ratio_1_all_bad", 1000, Pattern::kAllBad, 0, true, 3000},
    {"ratio_0_5_all_bad", 500, Pattern::kAllBad, 0, true, 4000},
    {"ratio_0_4_all_bad", 400, Pattern::kAllBad, 0, true, 4000},
    {"ratio_0_34_all_bad", 340, Pattern::kAllBad, 0, true, 4000},
    // Valid states every 2 state periods: 2 ms (1), 4 ms (0.5; the next valid state lands on the
    // tick that would pass the limit, as a lost state does), 5 ms (0.4), 5.9 ms (0.34).
    {"ratio_1_alternating", 1000, Pattern::kAlternating, 0, false, 0},
    {"ratio_0_5_alternating", 500, Pattern::kAlternating, 0, false, 0},
    {"ratio_0_4_alternating", 400, Pattern::kAlternating, 0, true, 4000},
    {"ratio_0_34_alternating", 340, Pattern::kAlternating, 0, true, 4000},
    {"ratio_1_burst_2", 1000, Pattern::kBurst, 2, false, 0},
    {"ratio_1_burst_3", 1000, Pattern::kBurst, 3, true, 3000},
    {"ratio_0_5_burst_1", 500, Pattern::kBurst, 1, false, 0},
    {"ratio_0_5_burst_2", 500, Pattern::kBurst, 2, true, 4000},
    // Below half the loop rate two state periods exceed the 3-period limit: one bad state is fatal,
    // as one lost state is.
    {"ratio_0_4_burst_1", 400, Pattern::kBurst, 1, true, 4000},
    {"ratio_0_34_burst_1", 340, Pattern::kBurst, 1, true, 4000},
    {"ratio_0_4_all_good", 400, Pattern::kNone, 0, false, 0},
    {"ratio_0_34_all_good", 340, Pattern::kNone, 0, false, 0},
};

class StateRateTest : public testing::LoopTest, public ::testing::WithParamInterface<StreamCase> {
 protected:
  [[nodiscard]] std::uint64_t state_time_us(std::uint64_t k) const { return k * 1'000'000U / GetParam().state_hz; }
  [[nodiscard]] std::uint64_t first_bad() const { return kLastGoodUs * GetParam().state_hz / 1'000'000U + 1U; }

  [[nodiscard]] bool is_bad(std::uint64_t k) const {
    const StreamCase& c = GetParam();
    const std::uint64_t b = first_bad();
    switch (c.pattern) {
      case Pattern::kNone:
        return false;
      case Pattern::kAllBad:
        return k >= b;
      case Pattern::kAlternating:
        return k >= b && (k - b) % 2U == 0U;
      case Pattern::kBurst:
        return k >= b && k < b + c.burst;
    }
    return false;
  }

  // Alternates the kinds of rejection so that every one is seen and counted.
  [[nodiscard]] hal::StateSample sample(std::uint64_t k, std::uint64_t t_us) const {
    hal::StateSample s = testing::hover_sample(t_us);
    if (is_bad(k)) {
      switch (k % 3U) {
        case 0:
          s.attitude_rad[0] = std::numeric_limits<float>::quiet_NaN();
          break;
        case 1:
          s.attitude_rad[1] = 1.5F;
          break;  // beyond the 1.4 rad tilt limit
        default:
          s.valid = false;
          break;
      }
    }
    return s;
  }
};

TEST_P(StateRateTest, FailsSafeInTimeWhateverTheRatio) {
  const StreamCase& c = GetParam();
  ASSERT_EQ(config_.stale_limit_us(), 3000U);
  const std::uint64_t start_us = now_us();
  std::uint64_t k = 0;
  std::uint64_t failsafe_at_us = 0;
  // 10 s of loop steps: the all-bad streams are the case of 10 s of bad states held armed.
  for (int tick = 0; tick < 10'000 && failsafe_at_us == 0; ++tick) {
    while (start_us + state_time_us(k) <= now_us()) {
      board_.state.publish(sample(k, start_us + state_time_us(k)));
      ++k;
    }
    if (tick == 0) {
      board_.arming.request(hal::ArmRequest::kArm);
    }
    const std::uint64_t t = now_us();
    step();
    ASSERT_NE(loop_.safety().mode(), FlightMode::kDisarmed) << "tick " << tick;
    if (loop_.safety().mode() == FlightMode::kFailsafe) {
      failsafe_at_us = t - start_us;
      EXPECT_FALSE(board_.esc.last().armed);
    }
  }
  if (c.fails_safe) {
    ASSERT_EQ(loop_.safety().mode(), FlightMode::kFailsafe) << "still armed after 10 s of this stream";
    EXPECT_EQ(loop_.safety().failsafe_reason(), FailsafeReason::kStateRejected);
    EXPECT_EQ(failsafe_at_us - kLastGoodUs, c.failsafe_after_us);
    EXPECT_LE(failsafe_at_us - kLastGoodUs, config_.stale_limit_us() + 1000U);
    EXPECT_EQ(board_.esc.last().raw, (std::array<std::int16_t, 4>{0, 0, 0, 0}));
  } else {
    EXPECT_EQ(loop_.safety().mode(), FlightMode::kArmed);
    EXPECT_TRUE(board_.esc.last().armed);
  }
  if (c.pattern != Pattern::kNone) {
    EXPECT_GT(loop_.safety().counters().rejected_samples, 0U);
  }
}

INSTANTIATE_TEST_SUITE_P(Streams, StateRateTest, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<StreamCase>& p) { return std::string(p.param.name); });

// A sample stamped in the future (clock skew on the source) reads as age 0 to the sample check;
// repeated, it must still run out after the stale limit from when it arrived.
TEST_F(LoopTest, FutureStampedSampleRepeatedForeverStillFailsSafe) {
  arm_with_fresh_state();
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  board_.state.publish(testing::hover_sample(now_us() + 1'000'000U));  // 1 s ahead
  const std::uint64_t arrived_us = now_us();
  std::uint64_t failsafe_at_us = 0;
  for (int i = 0; i < 2000 && failsafe_at_us == 0; ++i) {
    const std::uint64_t t = now_us();
    step();
    if (loop_.safety().mode() == FlightMode::kFailsafe) {
      failsafe_at_us = t;
    }
  }
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kFailsafe);
  EXPECT_EQ(loop_.safety().failsafe_reason(), FailsafeReason::kStateStale);
  EXPECT_EQ(failsafe_at_us - arrived_us, 4000U);  // first tick past the 3 ms limit
}

}  // namespace
}  // namespace windhover::app
