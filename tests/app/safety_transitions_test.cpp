// Every transition of the safety state machine (firmware/app/safety.hpp), one row each: the state
// it starts from, one step's input, what it must decide.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "firmware/app/safety.hpp"

namespace windhover::app {
namespace {

using hal::ArmRequest;
using S = SampleCheck;

constexpr std::uint64_t kLimitUs = 3000;
constexpr std::uint64_t kT0 = 1'000'000;  // the last fresh valid state of the setup

enum class From : std::uint8_t {
  kDisarmed,          // a valid state seen, no request
  kArmed,             // armed at kT0
  kArmedTwoRejected,  // armed at kT0, then two rejected samples (and repeats of them)
  kFailsafe,          // armed at kT0, then the state went stale
};

struct Row {
  const char* name;
  From from;
  ArmRequest request;
  S sample;
  std::uint64_t since_valid_us;  // this step's time after kT0 (the last fresh valid state)
  float thrust_ratio;
  FlightMode mode;
  FailsafeReason reason;
  ArmRefusal refusal;
  bool just_armed;
  bool fly;
};

constexpr float kLow = 0.5F;
constexpr float kHigh = 2.0F;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr auto D = FlightMode::kDisarmed;
constexpr auto A = FlightMode::kArmed;
constexpr auto F = FlightMode::kFailsafe;
constexpr auto kNoReason = FailsafeReason::kNone;
constexpr auto kStale = FailsafeReason::kStateStale;
constexpr auto kRejected = FailsafeReason::kStateRejected;
constexpr auto kOk = ArmRefusal::kNone;

const Row kRows[] = {
    // disarmed
    {"disarmed_stays_without_request", From::kDisarmed, ArmRequest::kNone, S::kFresh, 1000, kLow, D, kNoReason, kOk,
     false, false},
    {"disarmed_no_failsafe_on_stale", From::kDisarmed, ArmRequest::kNone, S::kStale, 9000, kLow, D, kNoReason, kOk,
     false, false},
    {"disarmed_no_failsafe_on_rejected", From::kDisarmed, ArmRequest::kNone, S::kNotFinite, 9000, kLow, D, kNoReason,
     kOk, false, false},
    {"disarmed_arms_on_fresh_low_thrust", From::kDisarmed, ArmRequest::kArm, S::kFresh, 1000, kLow, A, kNoReason, kOk,
     true, true},
    {"disarmed_refuses_high_thrust", From::kDisarmed, ArmRequest::kArm, S::kFresh, 1000, kHigh, D, kNoReason,
     ArmRefusal::kThrustTooHigh, false, false},
    {"disarmed_refuses_nan_thrust", From::kDisarmed, ArmRequest::kArm, S::kFresh, 1000, kNaN, D, kNoReason,
     ArmRefusal::kThrustTooHigh, false, false},
    {"disarmed_refuses_repeat", From::kDisarmed, ArmRequest::kArm, S::kRepeat, 1000, kLow, D, kNoReason,
     ArmRefusal::kNoFreshState, false, false},
    {"disarmed_refuses_no_state", From::kDisarmed, ArmRequest::kArm, S::kNone, 1000, kLow, D, kNoReason,
     ArmRefusal::kNoFreshState, false, false},
    {"disarmed_refuses_stale", From::kDisarmed, ArmRequest::kArm, S::kStale, 1000, kLow, D, kNoReason,
     ArmRefusal::kNoFreshState, false, false},
    {"disarmed_refuses_not_valid", From::kDisarmed, ArmRequest::kArm, S::kNotValid, 1000, kLow, D, kNoReason,
     ArmRefusal::kStateRejected, false, false},
    {"disarmed_refuses_not_finite", From::kDisarmed, ArmRequest::kArm, S::kNotFinite, 1000, kLow, D, kNoReason,
     ArmRefusal::kStateRejected, false, false},
    {"disarmed_refuses_out_of_range", From::kDisarmed, ArmRequest::kArm, S::kOutOfRange, 1000, kLow, D, kNoReason,
     ArmRefusal::kStateRejected, false, false},
    {"disarmed_disarm_stays", From::kDisarmed, ArmRequest::kDisarm, S::kFresh, 1000, kLow, D, kNoReason, kOk, false,
     false},
    // armed
    {"armed_flies_fresh", From::kArmed, ArmRequest::kNone, S::kFresh, 1000, kLow, A, kNoReason, kOk, false, true},
    {"armed_holds_on_repeat", From::kArmed, ArmRequest::kNone, S::kRepeat, 1000, kLow, A, kNoReason, kOk, false, false},
    {"armed_holds_at_the_limit", From::kArmed, ArmRequest::kNone, S::kRepeat, kLimitUs, kLow, A, kNoReason, kOk, false,
     false},
    {"armed_failsafe_past_the_limit_on_repeat", From::kArmed, ArmRequest::kNone, S::kRepeat, kLimitUs + 1, kLow, F,
     kStale, kOk, false, false},
    {"armed_holds_one_rejected", From::kArmed, ArmRequest::kNone, S::kNotFinite, 1000, kLow, A, kNoReason, kOk, false,
     false},
    {"armed_failsafe_rejected_past_the_limit", From::kArmed, ArmRequest::kNone, S::kOutOfRange, kLimitUs + 1, kLow, F,
     kRejected, kOk, false, false},
    {"armed_failsafe_on_stale", From::kArmed, ArmRequest::kNone, S::kStale, 1000, kLow, F, kStale, kOk, false, false},
    {"armed_failsafe_on_no_state", From::kArmed, ArmRequest::kNone, S::kNone, 1000, kLow, F, kStale, kOk, false, false},
    {"armed_fresh_just_in_time_flies", From::kArmed, ArmRequest::kNone, S::kFresh, kLimitUs + 1, kLow, A, kNoReason,
     kOk, false, true},
    {"armed_disarm", From::kArmed, ArmRequest::kDisarm, S::kFresh, 1000, kLow, D, kNoReason, kOk, false, false},
    {"armed_disarm_without_state", From::kArmed, ArmRequest::kDisarm, S::kNone, 9000, kLow, D, kNoReason, kOk, false,
     false},
    {"armed_arm_again_no_reset", From::kArmed, ArmRequest::kArm, S::kFresh, 1000, kLow, A, kNoReason, kOk, false, true},
    {"armed_arm_again_refused_keeps_flying", From::kArmed, ArmRequest::kArm, S::kRepeat, 1000, kLow, A, kNoReason,
     ArmRefusal::kNoFreshState, false, false},
    {"armed_third_rejected_failsafe", From::kArmedTwoRejected, ArmRequest::kNone, S::kNotValid, 2000, kLow, F,
     kRejected, kOk, false, false},
    {"armed_two_rejected_then_repeat_holds", From::kArmedTwoRejected, ArmRequest::kNone, S::kRepeat, 2000, kLow, A,
     kNoReason, kOk, false, false},
    {"armed_two_rejected_then_repeat_past_limit", From::kArmedTwoRejected, ArmRequest::kNone, S::kRepeat, kLimitUs + 1,
     kLow, F, kRejected, kOk, false, false},
    {"armed_two_rejected_then_fresh_flies", From::kArmedTwoRejected, ArmRequest::kNone, S::kFresh, 2000, kLow, A,
     kNoReason, kOk, false, true},
    // failsafe
    {"failsafe_stays_on_fresh", From::kFailsafe, ArmRequest::kNone, S::kFresh, 9000, kLow, F, kStale, kOk, false,
     false},
    {"failsafe_stays_on_stale", From::kFailsafe, ArmRequest::kNone, S::kStale, 9000, kLow, F, kStale, kOk, false,
     false},
    {"failsafe_refuses_arm", From::kFailsafe, ArmRequest::kArm, S::kFresh, 9000, kLow, F, kStale,
     ArmRefusal::kInFailsafe, false, false},
    {"failsafe_left_by_disarm", From::kFailsafe, ArmRequest::kDisarm, S::kStale, 9000, kLow, D, kNoReason, kOk, false,
     false},
};

SafetyInput input(ArmRequest r, S s, std::uint64_t now_us, float thrust = kLow) {
  SafetyInput in;
  in.request = r;
  in.sample = s;
  in.now_us = now_us;
  in.sample_time_us = now_us;
  in.thrust_demand_ratio = thrust;
  return in;
}

SafetyMonitor start(From from) {
  SafetyMonitor m(SafetyConfig{}, kLimitUs);
  if (from == From::kDisarmed) {
    (void)m.update(input(ArmRequest::kNone, S::kFresh, kT0));
    return m;
  }
  (void)m.update(input(ArmRequest::kArm, S::kFresh, kT0));
  if (from == From::kArmedTwoRejected) {
    (void)m.update(input(ArmRequest::kNone, S::kNotFinite, kT0 + 500));
    (void)m.update(input(ArmRequest::kNone, S::kRepeat, kT0 + 1000));
    (void)m.update(input(ArmRequest::kNone, S::kOutOfRange, kT0 + 1500));
  } else if (from == From::kFailsafe) {
    (void)m.update(input(ArmRequest::kNone, S::kStale, kT0 + 4000));
  }
  return m;
}

class SafetyTransition : public ::testing::TestWithParam<Row> {};

TEST_P(SafetyTransition, DecidesAsTheTableSays) {
  const Row& row = GetParam();
  SafetyMonitor m = start(row.from);
  const std::uint64_t failsafes_before = m.counters().failsafes;
  const FlightMode mode_before = m.mode();
  const SafetyDecision d = m.update(input(row.request, row.sample, kT0 + row.since_valid_us, row.thrust_ratio));
  EXPECT_EQ(d.mode, row.mode);
  EXPECT_EQ(m.mode(), row.mode);
  EXPECT_EQ(m.failsafe_reason(), row.reason);
  EXPECT_EQ(d.just_armed, row.just_armed);
  EXPECT_EQ(d.fly, row.fly);
  if (row.request == ArmRequest::kArm) {
    EXPECT_EQ(m.last_refusal(), row.refusal);
  }
  const bool entered_failsafe = row.mode == F && mode_before != F;
  EXPECT_EQ(m.counters().failsafes, failsafes_before + (entered_failsafe ? 1U : 0U));
  const hal::EscCommand flying{{4000, 4000, 4000, 4000}, true};
  const hal::EscCommand out = esc_command(d, flying);
  if (row.mode == A) {
    EXPECT_TRUE(out.armed);
  } else {
    EXPECT_FALSE(out.armed);
    EXPECT_EQ(out.raw, (std::array<std::int16_t, 4>{0, 0, 0, 0}));
  }
}

INSTANTIATE_TEST_SUITE_P(EveryTransition, SafetyTransition, ::testing::ValuesIn(kRows),
                         [](const ::testing::TestParamInfo<Row>& p) { return std::string(p.param.name); });

TEST(SafetyCountersTest, CountsAndNamesEachRejectionKind) {
  SafetyMonitor m(SafetyConfig{}, kLimitUs);
  const S kinds[] = {S::kFresh, S::kRepeat, S::kNone, S::kStale, S::kNotValid, S::kNotFinite, S::kOutOfRange};
  std::uint64_t t = kT0;
  for (std::size_t i = 0; i < std::size(kinds); ++i) {
    for (std::size_t n = 0; n <= i; ++n) {
      (void)m.update(input(ArmRequest::kNone, kinds[i], t += 1000));
    }
  }
  for (std::size_t i = 0; i < std::size(kinds); ++i) {
    EXPECT_EQ(m.counters().count(kinds[i]), i + 1) << to_string(kinds[i]);
  }
  EXPECT_EQ(m.counters().rejected_samples, 3U + 4U + 5U + 6U + 7U);
  EXPECT_EQ(m.counters().repeated_samples, 2U);
  EXPECT_STREQ(to_string(S::kNotFinite), "state not finite");
  EXPECT_STREQ(to_string(FailsafeReason::kStateStale), "state stale");
  EXPECT_STREQ(to_string(FailsafeReason::kStateRejected), "state rejected");
}

}  // namespace
}  // namespace windhover::app
