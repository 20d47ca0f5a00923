// Arming, failsafe and sample rejection through the whole flight loop (firmware/app/safety.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "loop_fixture.hpp"

namespace windhover::app {
namespace {

using testing::LoopTest;

bool motors_stopped(const hal::EscCommand& c) { return !c.armed && c.raw == std::array<std::int16_t, 4>{0, 0, 0, 0}; }

TEST_F(LoopTest, DisarmedLoopWritesTheSafeCommandEveryStep) {
  for (int i = 0; i < 20; ++i) {
    step_with_fresh_state();
  }
  EXPECT_EQ(board_.esc.writes(), 20U);
  EXPECT_TRUE(motors_stopped(board_.esc.last()));
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kDisarmed);
}

TEST_F(LoopTest, ArmingRefusedWithoutState) {
  board_.arming.request(hal::ArmRequest::kArm);
  step();
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kDisarmed);
  EXPECT_EQ(loop_.safety().last_refusal(), ArmRefusal::kNoFreshState);
  EXPECT_EQ(loop_.safety().counters().arm_refusals, 1U);
  EXPECT_TRUE(motors_stopped(board_.esc.last()));
}

TEST_F(LoopTest, ArmingRefusedWithStaleState) {
  board_.state.publish(testing::hover_sample(now_us()));
  board_.clock.advance_ns(4 * config_.period_ns());  // older than 3 periods
  board_.arming.request(hal::ArmRequest::kArm);
  step();
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kDisarmed);
  EXPECT_EQ(loop_.safety().last_refusal(), ArmRefusal::kNoFreshState);
  EXPECT_EQ(loop_.last_check(), SampleCheck::kStale);
}

TEST_F(LoopTest, ArmingRefusedWithInvalidState) {
  hal::StateSample s = testing::hover_sample(now_us());
  s.attitude_rad[0] = std::numeric_limits<float>::quiet_NaN();
  board_.state.publish(s);
  board_.arming.request(hal::ArmRequest::kArm);
  step();
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kDisarmed);
  EXPECT_EQ(loop_.safety().last_refusal(), ArmRefusal::kStateRejected);
}

TEST_F(LoopTest, ArmingRefusedWithHighThrustDemand) {
  // The vehicle sits 30 m below the hold point: the first armed step would demand full thrust.
  arm_with_fresh_state(-28.5F);
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kDisarmed);
  EXPECT_EQ(loop_.safety().last_refusal(), ArmRefusal::kThrustTooHigh);
  EXPECT_TRUE(motors_stopped(board_.esc.last()));
}

TEST_F(LoopTest, EveryRefusalIsCountedUnderItsOwnReason) {
  // A request repeated over steps: refused for the thrust on a fresh state, then for no fresh
  // state when the next step sees the same sample again. The last reason is the second; the
  // counts keep both, and only the refused requests are counted.
  arm_with_fresh_state(-28.5F);
  board_.arming.request(hal::ArmRequest::kArm);
  step();  // the same sample: a repeat
  arm_with_fresh_state(-28.5F);
  step();  // no request
  const SafetyCounters& c = loop_.safety().counters();
  EXPECT_EQ(loop_.safety().last_refusal(), ArmRefusal::kThrustTooHigh);
  EXPECT_EQ(c.arm_refusals, 3U);
  EXPECT_EQ(c.count(ArmRefusal::kThrustTooHigh), 2U);
  EXPECT_EQ(c.count(ArmRefusal::kNoFreshState), 1U);
  EXPECT_EQ(c.count(ArmRefusal::kNone), 0U);
  EXPECT_EQ(
      c.count(ArmRefusal::kStateRejected) + c.count(ArmRefusal::kInFailsafe) + c.count(ArmRefusal::kThrottleNotLow),
      0U);
}

TEST_F(LoopTest, ArmsWithFreshStateAndLowThrustAndCommandsTheMotors) {
  arm_with_fresh_state();
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  EXPECT_TRUE(board_.esc.last().armed);
  for (std::int16_t raw : board_.esc.last().raw) {
    EXPECT_GT(raw, 3000);  // hover is 55% throttle on the OS4
    EXPECT_LT(raw, 6000);
  }
}

TEST_F(LoopTest, FailsafeWithinTheStaleLimitAfterLosingTheStateAndNeverLeftSilently) {
  arm_with_fresh_state();
  for (int i = 0; i < 50; ++i) {
    step_with_fresh_state();
  }
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  // The estimator stops. The last sample ages; the stale limit is 3 periods.
  int steps_to_failsafe = 0;
  while (loop_.safety().mode() == FlightMode::kArmed && steps_to_failsafe < 100) {
    step();
    ++steps_to_failsafe;
  }
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kFailsafe);
  EXPECT_LE(steps_to_failsafe, static_cast<int>(config_.stale_limit_periods) + 1);
  EXPECT_EQ(loop_.safety().failsafe_reason(), FailsafeReason::kStateStale);
  EXPECT_TRUE(motors_stopped(board_.esc.last()));
  // The state comes back: still failsafe, motors still stopped; arming is refused.
  for (int i = 0; i < 20; ++i) {
    step_with_fresh_state();
  }
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kFailsafe);
  EXPECT_TRUE(motors_stopped(board_.esc.last()));
  arm_with_fresh_state();
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kFailsafe);
  EXPECT_EQ(loop_.safety().last_refusal(), ArmRefusal::kInFailsafe);
  // Only an explicit disarm leaves it; then a new arm request is needed.
  board_.arming.request(hal::ArmRequest::kDisarm);
  step_with_fresh_state();
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kDisarmed);
  step_with_fresh_state();
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kDisarmed);
  arm_with_fresh_state();
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kArmed);
}

TEST_F(LoopTest, SingleInvalidSampleIsRejectedCountedAndNotFlown) {
  arm_with_fresh_state();
  for (int i = 0; i < 10; ++i) {
    step_with_fresh_state();
  }
  const hal::EscCommand before = board_.esc.last();
  const float eta_before = loop_.cascade().status().channel[control::kZ].eta_hat;
  const std::uint64_t rejected_before = loop_.safety().counters().rejected_samples;
  hal::StateSample bad = testing::hover_sample(now_us(), 1.5F);
  bad.velocity_m_s[2] = std::numeric_limits<float>::infinity();
  board_.state.publish(bad);
  step();
  EXPECT_EQ(loop_.last_check(), SampleCheck::kNotFinite);
  EXPECT_EQ(loop_.safety().counters().rejected_samples, rejected_before + 1);
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  EXPECT_EQ(board_.esc.last().raw, before.raw);  // the last command is held, not recomputed
  EXPECT_EQ(loop_.cascade().status().channel[control::kZ].eta_hat, eta_before);
  step_with_fresh_state();
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kArmed);
}

TEST_F(LoopTest, OutOfRangeSamplesForTheConfiguredStepsEnterFailsafe) {
  arm_with_fresh_state();
  hal::StateSample tilted = testing::hover_sample(now_us());
  tilted.attitude_rad[1] = 1.5F;  // beyond the 1.4 rad limit
  for (std::uint32_t i = 0; i < config_.safety.invalid_limit_steps; ++i) {
    tilted.timestamp_us = now_us();
    board_.state.publish(tilted);
    EXPECT_EQ(loop_.safety().mode(), FlightMode::kArmed) << i;
    step();
    EXPECT_EQ(loop_.last_check(), SampleCheck::kOutOfRange);
  }
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kFailsafe);
  EXPECT_EQ(loop_.safety().failsafe_reason(), FailsafeReason::kStateRejected);
  EXPECT_TRUE(motors_stopped(board_.esc.last()));
}

TEST_F(LoopTest, EstimatorFlaggedInvalidIsRejected) {
  hal::StateSample s = testing::hover_sample(now_us());
  s.valid = false;
  board_.state.publish(s);
  step();
  EXPECT_EQ(loop_.last_check(), SampleCheck::kNotValid);
}

TEST_F(LoopTest, DisarmIsAlwaysAllowedAndStopsTheMotors) {
  arm_with_fresh_state();
  ASSERT_TRUE(board_.esc.last().armed);
  board_.arming.request(hal::ArmRequest::kDisarm);
  step();  // even without a fresh state
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kDisarmed);
  EXPECT_TRUE(motors_stopped(board_.esc.last()));
}

TEST_F(LoopTest, EstimatesIntegratorsAndObserversResetOnArming) {
  arm_with_fresh_state();
  for (int i = 0; i < 300; ++i) {
    step_with_fresh_state(1.2F);  // 0.3 m below the hold point: integral and eta_hat move
  }
  const control::ChannelStatus flown = loop_.cascade().status().channel[control::kZ];
  ASSERT_NE(flown.integral, 0.0F);
  ASSERT_GT(flown.eta_hat, gains_.channel[control::kZ].eta0);
  board_.arming.request(hal::ArmRequest::kDisarm);
  step_with_fresh_state();
  arm_with_fresh_state();
  const control::ChannelStatus fresh = loop_.cascade().status().channel[control::kZ];
  EXPECT_EQ(fresh.integral, 0.0F);  // the first step after arming starts from zero
  EXPECT_FLOAT_EQ(fresh.eta_hat, gains_.channel[control::kZ].eta0);
  EXPECT_FLOAT_EQ(fresh.theta_hat, gains_.channel[control::kZ].theta0_ratio * nominal_.mass_kg);
  for (float f : loop_.cascade().status().disturbance_estimate) {
    EXPECT_EQ(f, 0.0F);
  }
}

TEST_F(LoopTest, RepeatedSampleHoldsTheCommandWithoutRunningTheController) {
  arm_with_fresh_state();
  step_with_fresh_state();
  const std::uint64_t repeats = loop_.safety().counters().repeated_samples;
  step();  // no new sample this period
  EXPECT_EQ(loop_.last_check(), SampleCheck::kRepeat);
  EXPECT_EQ(loop_.safety().counters().repeated_samples, repeats + 1);
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kArmed);
}

TEST_F(LoopTest, GapInTheSamplesTripsTheDtGuard) {
  arm_with_fresh_state();
  step_with_fresh_state();
  EXPECT_EQ(loop_.dt_guard_trips(), 0U);
  step();  // one period without a new sample
  step_with_fresh_state();
  EXPECT_EQ(loop_.dt_guard_trips(), 1U);
}

TEST_F(LoopTest, MissionFromArmingStartsWhereTheEstimatePutsTheVehicleAndStaysThere) {
  // An estimate 30 m below the hold point (a frame whose origin is off, as a GNSS estimate's is by
  // the receiver's error): the absolute mission demands a climb at arming, which the thrust check
  // refuses; the same mission from the arming point is a hold there.
  arm_with_fresh_state(-28.5F);
  ASSERT_EQ(loop_.safety().last_refusal(), ArmRefusal::kThrustTooHigh);
  config_.mission_frame = MissionFrame::kFromArming;
  ASSERT_TRUE(loop_.configure(nominal_, gains_, config_).ok());
  hal::StateSample s = testing::hover_sample(now_us());
  s.position_m = {0.7F, -0.4F, -28.5F};
  board_.state.publish(s);
  board_.arming.request(hal::ArmRequest::kArm);
  step();
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  EXPECT_FLOAT_EQ(loop_.mission_offset_m()[0], 0.7F);
  EXPECT_FLOAT_EQ(loop_.mission_offset_m()[1], -0.4F);
  EXPECT_FLOAT_EQ(loop_.mission_offset_m()[2], -30.0F);  // the hold mission starts at z = 1.5 m
  EXPECT_FLOAT_EQ(loop_.setpoint().x.pos, 0.7F);
  EXPECT_FLOAT_EQ(loop_.setpoint().z.pos, -28.5F);
  // Later samples elsewhere do not move the mission's origin: it is fixed at arming.
  for (int i = 0; i < 5; ++i) {
    s = testing::hover_sample(now_us(), -28.2F);
    board_.state.publish(s);
    step();
  }
  EXPECT_FLOAT_EQ(loop_.mission_offset_m()[2], -30.0F);
  EXPECT_FLOAT_EQ(loop_.setpoint().z.pos, -28.5F);
  EXPECT_FLOAT_EQ(loop_.setpoint().x.pos, 0.7F);
}

TEST_F(LoopTest, AbsoluteMissionHasNoOffset) {
  arm_with_fresh_state(1.4F);
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  EXPECT_EQ(loop_.mission_offset_m(), (std::array<float, 3>{}));
  EXPECT_FLOAT_EQ(loop_.setpoint().z.pos, 1.5F);
}

// The STM32H743 image's mission source (PointHold: no scripted mission) without a pilot: from the
// arming point it holds exactly the estimate's position at arming, yaw north, nothing moving, and
// later samples do not move it; in the absolute frame it holds the frame's origin.
using PointHoldLoopTest = testing::LoopTestOn<PointHold>;

TEST_F(PointHoldLoopTest, FromArmingHoldsExactlyTheArmingPoint) {
  config_.mission_frame = MissionFrame::kFromArming;
  ASSERT_TRUE(loop_.configure(nominal_, gains_, config_).ok());
  hal::StateSample s = testing::hover_sample(now_us());
  s.position_m = {0.7F, -0.4F, -28.5F};
  board_.state.publish(s);
  board_.arming.request(hal::ArmRequest::kArm);
  step();
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  EXPECT_EQ(loop_.mission_offset_m(), (std::array<float, 3>{0.7F, -0.4F, -28.5F}));
  for (int i = 0; i < 5; ++i) {
    step_with_fresh_state(-28.2F);
  }
  const control::Setpoint& sp = loop_.setpoint();
  EXPECT_EQ(sp.x.pos, 0.7F);
  EXPECT_EQ(sp.y.pos, -0.4F);
  EXPECT_EQ(sp.z.pos, -28.5F);
  EXPECT_EQ(sp.yaw.pos, 0.0F);
  EXPECT_EQ(sp.z.vel, 0.0F);
  EXPECT_EQ(sp.z.acc, 0.0F);
  EXPECT_EQ(loop_.mission_offset_m()[2], -28.5F);
}

TEST_F(PointHoldLoopTest, AbsoluteHoldsTheFrameOrigin) {
  arm_with_fresh_state(0.0F);
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  EXPECT_EQ(loop_.mission_offset_m(), (std::array<float, 3>{}));
  EXPECT_EQ(loop_.setpoint().z.pos, 0.0F);
  EXPECT_EQ(loop_.setpoint().x.pos, 0.0F);
}

TEST(LoopConfigCheck, RateOutsideTheLoopRangeIsNamed) {
  LoopConfig c;
  c.rate_hz = 9000.0F;
  const control::ConfigIssue issue = validate(c);
  ASSERT_FALSE(issue.ok());
  EXPECT_STREQ(issue.key, "rate_hz");
  EXPECT_EQ(issue.max, 8000.0);
}

}  // namespace
}  // namespace windhover::app
