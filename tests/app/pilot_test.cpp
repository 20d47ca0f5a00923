// Flying with a pilot on the memory board (docs/pilot.md): arming by switch, disarm by switch, the
// land detector (judged by time: the same outcome at 400 Hz and 1 kHz), RC loss -> land -> disarm
// on touchdown, RC loss with a stale estimate -> the existing failsafe, bumpless mode switching,
// and the stick-driven hold point's speed. The vehicle's state is what each test publishes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "firmware/app/flight_loop.hpp"
#include "firmware/app/rc_mapping.hpp"
#include "hal/memory/memory_hal.hpp"
#include "sil/config/airframe.hpp"
#include "sil/missions/mission_player.hpp"
#include "sil/sim/gain_file.hpp"

namespace windhover::app {
namespace {

using Board = hal::memory::MemoryBoard<TelemetryRecord>;

struct Sticks {
  float roll{0.0F};
  float pitch{0.0F};
  float yaw{0.0F};
  float throttle{0.0F};
  bool arm{false};
  std::uint8_t mode{0};
  bool failsafe{false};
};

// A flight loop with a pilot on a memory board. MissionT is its mission source: the test missions'
// player (PilotLoop: MissionPlayer's default, the hold mission), or PointHold as in the STM32H743
// image.
template <typename MissionT>
class PilotLoopOn {
 public:
  explicit PilotLoopOn(float rate_hz, MissionT mission = MissionT{}) : loop_{board_, mission} {
    config_.rate_hz = rate_hz;
    config_.pilot.enabled = true;
    const auto nominal = sil::load_airframe_by_name("os4").params.cast<float>();
    const auto gains = sil::load_gains(sil::find_gains("os4")).config;
    ok_ = loop_.configure(nominal, gains, config_).ok();
  }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::uint64_t now_us() const { return board_.clock.now_ns() / 1000U; }
  [[nodiscard]] double t_s() const { return static_cast<double>(board_.clock.now_ns()) * 1e-9; }

  // One step: the vehicle's state (when publish_state) and the sticks (when publish_rc), both
  // stamped now, then the loop, then the clock one period on.
  void step(bool publish_state = true, bool publish_rc = true) {
    if (publish_state) {
      hal::StateSample s;
      s.timestamp_us = now_us();
      s.valid = true;
      s.position_m = position_m;
      s.velocity_m_s = velocity_m_s;
      s.attitude_rad = {0.0F, 0.0F, yaw_rad};
      board_.state.publish(s);
    }
    if (publish_rc) {
      hal::PilotSample p;
      p.timestamp_us = now_us();
      p.valid = true;
      p.roll = sticks.roll;
      p.pitch = sticks.pitch;
      p.yaw = sticks.yaw;
      p.throttle = sticks.throttle;
      p.arm_switch = sticks.arm;
      p.mode_switch = sticks.mode;
      p.receiver_failsafe = sticks.failsafe;
      board_.pilot.publish(p);
    }
    loop_.step(board_.clock.now_ns());
    board_.clock.advance_ns(config_.period_ns());
  }
  void run_s(double seconds, bool publish_state = true, bool publish_rc = true) {
    const auto n = static_cast<int>(std::lround(seconds * static_cast<double>(config_.rate_hz)));
    for (int i = 0; i < n; ++i) {
      step(publish_state, publish_rc);
    }
  }
  // Runs until pred() holds or `limit_s` passed; returns the time it took (or -1).
  template <typename Pred>
  double run_until(Pred pred, double limit_s) {
    const double start = t_s();
    while (t_s() - start < limit_s) {
      step();
      if (pred()) {
        return t_s() - start;
      }
    }
    return -1.0;
  }
  // Switch low then high with the throttle at its bottom: armed.
  void arm() {
    sticks.arm = false;
    sticks.throttle = 0.0F;
    step();
    sticks.arm = true;
    step();
  }
  [[nodiscard]] bool armed() const { return loop_.safety().mode() == FlightMode::kArmed; }

  Sticks sticks{};
  std::array<float, 3> position_m{0.0F, 0.0F, 0.0F};
  std::array<float, 3> velocity_m_s{};
  float yaw_rad{0.0F};
  LoopConfig config_{};
  Board board_{};
  FlightLoop<Board, MissionT> loop_;
  bool ok_{false};
};

using PilotLoop = PilotLoopOn<missions::MissionPlayer>;
static_assert(missions::MissionPlayer{}.mission() == missions::Mission::kHold);

TEST(PilotArming, SwitchWithThrottleHighIsRefused) {
  PilotLoop p(1000.0F);
  ASSERT_TRUE(p.ok());
  p.sticks.throttle = 0.5F;
  p.step();
  p.sticks.arm = true;
  p.step();
  EXPECT_FALSE(p.armed());
  EXPECT_EQ(p.loop_.safety().last_refusal(), ArmRefusal::kThrottleNotLow);
  EXPECT_EQ(p.loop_.safety().counters().arm_refusals, 1U);
  // Lowering the throttle with the switch still at ARM does not arm: arming is the switch's edge.
  p.sticks.throttle = 0.0F;
  p.run_s(0.5);
  EXPECT_FALSE(p.armed());
}

TEST(PilotArming, SwitchWithThrottleLowArms) {
  PilotLoop p(1000.0F);
  ASSERT_TRUE(p.ok());
  p.arm();
  EXPECT_TRUE(p.armed());
  EXPECT_EQ(p.loop_.pilot_mode(), PilotMode::kPositionHold);
  EXPECT_TRUE(p.board_.esc.last().armed);
}

TEST(PilotArming, SwitchAlreadyAtArmWhenTheLinkComesUpDoesNotArm) {
  PilotLoop p(1000.0F);
  ASSERT_TRUE(p.ok());
  p.sticks.arm = true;
  p.run_s(0.5);
  EXPECT_FALSE(p.armed());
}

TEST(PilotArming, NoArmingWithoutAUsableLinkOrInReceiverFailsafe) {
  PilotLoop p(1000.0F);
  ASSERT_TRUE(p.ok());
  p.sticks.failsafe = true;
  p.step();
  p.sticks.arm = true;
  p.step();
  EXPECT_FALSE(p.armed());
}

TEST(PilotArming, SwitchDisarmsAtAnyTime) {
  PilotLoop p(1000.0F);
  ASSERT_TRUE(p.ok());
  p.arm();
  p.sticks.throttle = 0.9F;  // climbing, in the air
  p.position_m = {0.0F, 0.0F, 5.0F};
  p.velocity_m_s = {0.0F, 0.0F, 1.0F};
  p.run_s(1.0);
  ASSERT_TRUE(p.armed());
  p.sticks.arm = false;
  p.step();
  EXPECT_EQ(p.loop_.safety().mode(), FlightMode::kDisarmed);
  EXPECT_FALSE(p.board_.esc.last().armed);
}

// Hover with the throttle at centre (thrust about the weight, no vertical speed) for 10 s: never
// landed. Then throttle down on the ground (the state stays at z = 0, vz = 0): the controller's
// thrust sinks as its hold point descends into the ground and the detector disarms once its
// condition has held for land_time_s. Returns the time from the throttle going down to the disarm.
double land_after_hover(float rate_hz) {
  PilotLoop p(rate_hz);
  EXPECT_TRUE(p.ok());
  p.arm();
  p.sticks.throttle = 0.5F;
  p.run_s(10.0);
  EXPECT_TRUE(p.armed()) << "disarmed in hover at " << rate_hz << " Hz";
  EXPECT_EQ(p.loop_.land_disarms(), 0U);
  // Descending at 1 m/s with the throttle down: not landed either (vertical speed).
  p.sticks.throttle = 0.0F;
  p.velocity_m_s = {0.0F, 0.0F, -1.0F};
  p.run_s(5.0);
  EXPECT_TRUE(p.armed()) << "disarmed while descending at " << rate_hz << " Hz";
  p.velocity_m_s = {};
  const double t = p.run_until([&] { return !p.armed(); }, 20.0);
  EXPECT_EQ(p.loop_.land_disarms(), 1U);
  EXPECT_EQ(p.loop_.safety().mode(), FlightMode::kDisarmed);
  return t;
}

TEST(PilotLandDetector, DisarmsAfterLandingNotInHoverSameTimeAtTwoRates) {
  const double t400 = land_after_hover(400.0F);
  const double t1000 = land_after_hover(1000.0F);
  std::printf("touchdown to disarm: %.4f s at 400 Hz, %.4f s at 1 kHz\n", t400, t1000);
  const float land_time_s = PilotConfig{}.land_time_s;
  EXPECT_GE(t400, land_time_s);
  EXPECT_GE(t1000, land_time_s);
  EXPECT_LE(t400, land_time_s + 1.5);  // the thrust sinks below half the weight within 1.5 s
  EXPECT_LE(t1000, land_time_s + 1.5);
  EXPECT_NEAR(t400, t1000, 0.05);  // judged by time: the rate does not change the outcome
}

TEST(PilotLandDetector, ArmedAndLeftOnTheGroundDisarmsAfterThePreflightTime) {
  for (float rate : {400.0F, 1000.0F}) {
    PilotLoop p(rate);
    ASSERT_TRUE(p.ok());
    p.arm();
    const double t = p.run_until([&] { return !p.armed(); }, 30.0);
    const float pre = PilotConfig{}.preflight_disarm_s;
    EXPECT_GE(t, pre) << rate;
    EXPECT_LE(t, pre + 1.5) << rate;
  }
}

// RC lost in hold (no RCInput): after rc_loss_timeout_s the vehicle lands where it is at
// land_speed_m_s, and the land detector disarms it on touchdown. Judged by time at both rates.
TEST(PilotRcLoss, LandsAndDisarmsOnTouchdown) {
  for (float rate : {400.0F, 1000.0F}) {
    PilotLoop p(rate);
    ASSERT_TRUE(p.ok());
    p.arm();
    p.sticks.throttle = 0.5F;
    p.position_m = {1.0F, 2.0F, 3.0F};
    p.run_s(2.0);
    ASSERT_EQ(p.loop_.pilot_mode(), PilotMode::kPositionHold);
    // The link goes silent: the mode changes once the last RCInput is older than the timeout.
    const double lost_at = p.t_s();
    while (p.loop_.pilot_mode() == PilotMode::kPositionHold && p.t_s() - lost_at < 2.0) {
      p.step(true, false);
    }
    const double detected = p.t_s() - lost_at;
    const double timeout = PilotConfig{}.rc_loss_timeout_s;
    EXPECT_EQ(p.loop_.pilot_mode(), PilotMode::kRcLossLand) << rate;
    EXPECT_GE(detected, timeout) << rate;
    EXPECT_LE(detected, timeout + 2.0 / rate + 1e-6) << rate;
    // Descending: the setpoint goes down at the land speed, from where the vehicle was.
    p.velocity_m_s = {0.0F, 0.0F, -0.7F};
    p.run_s(1.0, true, false);
    EXPECT_NEAR(p.loop_.setpoint().z.vel, -PilotConfig{}.land_speed_m_s, 1e-6) << rate;
    EXPECT_NEAR(p.loop_.setpoint().z.pos, 3.0F - 1.0F * PilotConfig{}.land_speed_m_s, 0.01) << rate;
    EXPECT_NEAR(p.loop_.setpoint().x.pos, 1.0F, 1e-5) << rate;
    EXPECT_TRUE(p.armed());
    // The vehicle follows the descent (as the hold point, 0.7 m/s) down to the ground at z = 0,
    // where it stops: touchdown.
    while (p.position_m[2] > 0.0F) {
      p.position_m[2] = std::max(0.0F, p.position_m[2] - PilotConfig{}.land_speed_m_s / rate);
      p.step(true, false);
    }
    ASSERT_TRUE(p.armed()) << rate;
    p.velocity_m_s = {};
    double t = 0.0;
    while (p.armed() && t < 10.0) {
      p.step(true, false);
      t += 1.0 / rate;
    }
    EXPECT_FALSE(p.armed()) << rate;
    EXPECT_EQ(p.loop_.land_disarms(), 1U) << rate;
    EXPECT_GE(t, PilotConfig{}.land_time_s) << rate;
    EXPECT_LE(t, PilotConfig{}.land_time_s + 1.5) << rate;
  }
}

TEST(PilotRcLoss, ReceiverFailsafeFlagIsRcLossAtOnceAndHoldIsConfigurable) {
  PilotLoop p(1000.0F);
  p.config_.pilot.rc_loss_action = RcLossAction::kHold;
  ASSERT_TRUE(p.loop_
                  .configure(sil::load_airframe_by_name("os4").params.cast<float>(),
                             sil::load_gains(sil::find_gains("os4")).config, p.config_)
                  .ok());
  p.arm();
  p.sticks.throttle = 0.5F;
  p.run_s(1.0);
  p.sticks.failsafe = true;
  p.step();
  EXPECT_EQ(p.loop_.pilot_mode(), PilotMode::kRcLossHold);
  p.run_s(1.0);
  EXPECT_FLOAT_EQ(p.loop_.setpoint().z.vel, 0.0F);
  // The link comes back: the RC-loss mode stays until the mode switch is moved.
  p.sticks.failsafe = false;
  p.run_s(0.5);
  EXPECT_EQ(p.loop_.pilot_mode(), PilotMode::kRcLossHold);
  p.sticks.mode = 1;
  p.step();
  EXPECT_EQ(p.loop_.pilot_mode(), PilotMode::kPositionHold);
}

// RC lost and landing when the estimate goes stale: the existing failsafe (safety.hpp) takes over
// within its stale limit, whatever the pilot logic is doing.
TEST(PilotRcLoss, StaleEstimateDuringTheLandingFallsBackToTheFailsafe) {
  PilotLoop p(1000.0F);
  ASSERT_TRUE(p.ok());
  p.arm();
  p.sticks.throttle = 0.5F;
  p.position_m = {0.0F, 0.0F, 3.0F};
  p.run_s(1.0);
  p.run_s(0.6, true, false);
  ASSERT_EQ(p.loop_.pilot_mode(), PilotMode::kRcLossLand);
  const std::uint64_t limit_us = p.config_.stale_limit_us();
  int steps = 0;
  while (p.loop_.safety().mode() == FlightMode::kArmed && steps < 100) {
    p.step(false, false);
    ++steps;
  }
  EXPECT_EQ(p.loop_.safety().mode(), FlightMode::kFailsafe);
  EXPECT_EQ(p.loop_.safety().failsafe_reason(), FailsafeReason::kStateStale);
  EXPECT_LE(static_cast<std::uint64_t>(steps) * 1000U, limit_us + 1000U);
  EXPECT_FALSE(p.board_.esc.last().armed);
  EXPECT_EQ(p.loop_.land_disarms(), 0U);
}

TEST(PilotModes, SwitchingIsBumpless) {
  PilotLoop p(1000.0F);
  ASSERT_TRUE(p.ok());
  p.position_m = {0.3F, -0.2F, 1.4F};
  p.yaw_rad = 0.1F;
  p.arm();
  p.sticks.throttle = 0.5F;
  p.step();
  // Hold: the point is where the vehicle armed.
  EXPECT_FLOAT_EQ(p.loop_.setpoint().x.pos, 0.3F);
  EXPECT_FLOAT_EQ(p.loop_.setpoint().z.pos, 1.4F);
  EXPECT_NEAR(p.loop_.setpoint().yaw.pos, 0.1F, 1e-6);
  // The vehicle has drifted; to the mission (hold at (0, 0, 1.5) from where it is).
  p.position_m = {0.5F, 0.1F, 1.6F};
  p.step();
  p.sticks.mode = 2;
  p.step();
  EXPECT_EQ(p.loop_.pilot_mode(), PilotMode::kMission);
  EXPECT_NEAR(p.loop_.setpoint().x.pos, 0.5F, 1e-6);
  EXPECT_NEAR(p.loop_.setpoint().y.pos, 0.1F, 1e-6);
  EXPECT_NEAR(p.loop_.setpoint().z.pos, 1.6F, 1e-6);
  // Back to the hold: the point starts where the vehicle is now.
  p.position_m = {0.7F, 0.2F, 1.7F};
  p.yaw_rad = -0.2F;
  p.step();
  p.sticks.mode = 0;
  p.step();
  EXPECT_EQ(p.loop_.pilot_mode(), PilotMode::kPositionHold);
  EXPECT_NEAR(p.loop_.setpoint().x.pos, 0.7F, 1e-6);
  EXPECT_NEAR(p.loop_.setpoint().z.pos, 1.7F, 1e-6);
  EXPECT_NEAR(p.loop_.setpoint().yaw.pos, -0.2F, 1e-6);
}

// The STM32H743 image's mission source (PointHold, no scripted mission): the mode switch's high
// position holds exactly where the vehicle is when it is selected, yaw north, nothing moving, and
// the point stays there while the vehicle drifts.
TEST(PilotModes, ImageMissionSourceHoldsWhereTheVehicleIs) {
  PilotLoopOn<PointHold> p(1000.0F);
  ASSERT_TRUE(p.ok());
  p.arm();
  p.sticks.throttle = 0.5F;
  p.step();
  ASSERT_EQ(p.loop_.pilot_mode(), PilotMode::kPositionHold);
  p.position_m = {2.5F, -1.25F, 3.75F};
  p.yaw_rad = 0.4F;
  p.step();
  p.sticks.mode = 2;
  p.step();
  ASSERT_EQ(p.loop_.pilot_mode(), PilotMode::kMission);
  for (int i = 0; i < 500; ++i) {  // 0.5 s, the vehicle drifting away from the point
    p.position_m[0] += 1.0e-3F;
    p.step();
  }
  ASSERT_TRUE(p.armed());
  const control::Setpoint& sp = p.loop_.setpoint();
  EXPECT_EQ(sp.x.pos, 2.5F);
  EXPECT_EQ(sp.y.pos, -1.25F);
  EXPECT_EQ(sp.z.pos, 3.75F);
  EXPECT_EQ(sp.yaw.pos, 0.0F);
  EXPECT_EQ(sp.x.vel, 0.0F);
  EXPECT_EQ(sp.z.acc, 0.0F);
  EXPECT_EQ(p.loop_.mission_offset_m(), (std::array<float, 3>{2.5F, -1.25F, 3.75F}));
}

TEST(PilotModes, StickVelocityMovesTheHoldPointAtTheCommandedSpeed) {
  for (float rate : {400.0F, 1000.0F}) {
    PilotLoop p(rate);
    ASSERT_TRUE(p.ok());
    p.position_m = {0.0F, 0.0F, 2.0F};
    p.arm();
    p.sticks.throttle = 0.5F;
    p.step();
    const float x0 = p.loop_.hold().point_m()[0];
    // Full forward at yaw 0 for 2 s: +x at max_horizontal_speed_m_s.
    p.sticks.pitch = 1.0F;
    p.run_s(2.0);
    const float vmax = PilotConfig{}.max_horizontal_speed_m_s;
    EXPECT_NEAR(p.loop_.hold().point_m()[0] - x0, 2.0F * vmax, 0.01F) << rate;
    EXPECT_NEAR(p.loop_.setpoint().x.vel, vmax, 1e-5) << rate;
    EXPECT_NEAR(p.loop_.hold().point_m()[1], 0.0F, 1e-4) << rate;
    // Heading 90 degrees (nose along +y): forward is +y, roll right is +x... seen from above.
    p.sticks.pitch = 0.0F;
    p.sticks.roll = 1.0F;
    p.yaw_rad = 1.5707963F;
    const float x1 = p.loop_.hold().point_m()[0];
    p.run_s(1.0);
    EXPECT_NEAR(p.loop_.hold().point_m()[0] - x1, vmax, 0.01F) << rate;
    // Full throttle: climb at max_climb_m_s; half-way down: half the descent speed past the deadband.
    p.sticks.roll = 0.0F;
    p.sticks.throttle = 1.0F;
    const float z0 = p.loop_.hold().point_m()[2];
    p.run_s(1.0);
    EXPECT_NEAR(p.loop_.hold().point_m()[2] - z0, PilotConfig{}.max_climb_m_s, 0.01F) << rate;
    // Yaw stick right: the yaw setpoint turns clockwise (negative) at max_yaw_rate_rad_s.
    p.sticks.throttle = 0.5F;
    p.sticks.yaw = 1.0F;
    const float yaw0 = p.loop_.hold().yaw_rad();
    p.run_s(0.5);
    EXPECT_NEAR(p.loop_.hold().yaw_rad() - yaw0, -0.5F * PilotConfig{}.max_yaw_rate_rad_s, 0.01F) << rate;
  }
}

TEST(RcMapping, ChannelsToThePilotSample) {
  RcMapping map;
  ASSERT_TRUE(validate(map).ok());
  dronecan::RcInput m;
  for (int us : {2000, 1250, 1000, 1500, 1900, 1500}) {
    (void)m.rcin.push_back(static_cast<std::uint16_t>(us));
  }
  const hal::PilotSample s = pilot_sample_from(m, map, 123, 7);
  EXPECT_TRUE(s.valid);
  EXPECT_FLOAT_EQ(s.roll, 1.0F);
  EXPECT_FLOAT_EQ(s.pitch, -0.5F);
  EXPECT_FLOAT_EQ(s.throttle, 0.0F);
  EXPECT_FLOAT_EQ(s.yaw, 0.0F);
  EXPECT_TRUE(s.arm_switch);
  EXPECT_EQ(s.mode_switch, 1U);
  EXPECT_EQ(s.timestamp_us, 123U);
  EXPECT_FALSE(s.receiver_failsafe);
  // Too few channels, or one outside the valid window: not valid.
  dronecan::RcInput few;
  (void)few.rcin.push_back(1500);
  EXPECT_FALSE(pilot_sample_from(few, map, 0, 0).valid);
  m.rcin[2] = 0;
  EXPECT_FALSE(pilot_sample_from(m, map, 0, 0).valid);
  m.rcin[2] = 1000;
  m.status = dronecan::RcInput::kStatusFailsafe;
  EXPECT_TRUE(pilot_sample_from(m, map, 0, 0).receiver_failsafe);
}

TEST(RcMapping, BadMappingsNameTheKey) {
  RcMapping map;
  map.yaw.channel = 1;
  control::ConfigIssue issue = validate(map);
  ASSERT_FALSE(issue.ok());
  EXPECT_STREQ(issue.key, "rc.yaw.channel");
  map = RcMapping{};
  map.throttle.centre_us = 2100;
  issue = validate(map);
  ASSERT_FALSE(issue.ok());
  EXPECT_STREQ(issue.key, "rc.throttle.centre_us");
  map = RcMapping{};
  map.arm.channel = 40;
  issue = validate(map);
  ASSERT_FALSE(issue.ok());
  EXPECT_STREQ(issue.key, "rc.arm.channel");
}

TEST(PilotConfigCheck, OutOfRangeIsRejectedByTheLoop) {
  LoopConfig c;
  c.pilot.rc_loss_timeout_s = 0.0F;
  const control::ConfigIssue issue = validate(c);
  ASSERT_FALSE(issue.ok());
  EXPECT_STREQ(issue.key, "pilot.rc_loss_timeout_s");
}

}  // namespace
}  // namespace windhover::app
