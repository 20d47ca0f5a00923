// PWM timing and compare values, and what TimerPwmOutput programs into a TIM1 block in memory.
#include <gtest/gtest.h>

#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/drivers/pwm_output.hpp"

namespace windhover::boards::stm32h743 {
namespace {

TEST(Stm32Pwm, FourHundredHertzFrom240MHzUses24CountsPerMicrosecond) {
  const auto t = pwm_timing(Board::kPwm);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->counts_per_us, 24U);
  EXPECT_EQ(t->prescaler, 9U);          // 240 MHz / 10 = 24 MHz
  EXPECT_EQ(t->period_counts, 60000U);  // 2500 us, fits 16 bits
}

TEST(Stm32Pwm, FiftyHertzStillFitsTheSixteenBitCounter) {
  PwmConfig c = Board::kPwm;
  c.frame_rate_hz = 50U;
  const auto t = pwm_timing(c);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->counts_per_us, 3U);
  EXPECT_EQ(t->period_counts, 60000U);
  EXPECT_LE(t->period_counts, 65536U);
}

TEST(Stm32Pwm, ImpossibleFramesAreRefused) {
  PwmConfig c = Board::kPwm;
  c.frame_rate_hz = 1000U;  // 1000 us frame cannot hold a 2000 us pulse
  EXPECT_FALSE(pwm_timing(c).has_value());
  c.frame_rate_hz = 0U;
  EXPECT_FALSE(pwm_timing(c).has_value());
  c = Board::kPwm;
  c.max_pulse_us = c.min_pulse_us;
  EXPECT_FALSE(pwm_timing(c).has_value());
}

TEST(Stm32Pwm, CompareValuesMapRawCommandsOntoOneToTwoMilliseconds) {
  const PwmConfig c = Board::kPwm;
  const PwmTiming t = *pwm_timing(c);
  struct Case {
    std::int16_t raw;
    bool armed;
    std::uint32_t compare;
  };
  const Case cases[] = {
      {0, true, 24000U},      // 1000 us
      {8191, true, 48000U},   // 2000 us
      {4096, true, 36001U},   // 24000 + round(4096 * 24000 / 8191) = 24000 + 12001
      {-5, true, 24000U},     // reverse is not a thing here: clamped to stop
      {9000, true, 48000U},   // clamped to full
      {8191, false, 24000U},  // disarmed: the disarmed pulse whatever the command
  };
  for (const Case& k : cases) {
    EXPECT_EQ(pwm_compare(c, t, k.raw, k.armed), k.compare) << k.raw << " " << k.armed;
  }
}

TEST(Stm32Pwm, StartConfiguresFourPreloadedPwmChannelsWithTheDisarmedPulse) {
  AdvancedTimerRegisters tim{};
  TimerPwmOutput pwm(tim);
  ASSERT_TRUE(pwm.start(Board::kPwm));
  EXPECT_EQ(tim.PSC, 9U);
  EXPECT_EQ(tim.ARR, 59999U);
  EXPECT_EQ(tim.CCMR1, 0x6868U);  // OC1M = OC2M = 0b0110 (PWM mode 1), OC1PE = OC2PE = 1
  EXPECT_EQ(tim.CCMR2, 0x6868U);
  EXPECT_EQ(tim.CCER, 0x1111U);  // CC1E..CC4E, active high
  EXPECT_NE(tim.BDTR & tim::kBdtrMoe, 0U);
  EXPECT_EQ(tim.CR1, tim::kCr1Arpe | tim::kCr1Cen);
  EXPECT_EQ(tim.EGR, tim::kEgrUg);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(tim.CCR[i], 24000U) << i;
  }
  hal::EscCommand command;
  command.armed = true;
  command.raw = {0, 2048, 4096, 8191};
  pwm.write(command);
  EXPECT_EQ(tim.CCR[0], 24000U);
  EXPECT_EQ(tim.CCR[1], 24000U + 6001U);
  EXPECT_EQ(tim.CCR[2], 36001U);
  EXPECT_EQ(tim.CCR[3], 48000U);
  pwm.write(hal::EscCommand{});
  EXPECT_EQ(tim.CCR[3], 24000U);
}

}  // namespace
}  // namespace windhover::boards::stm32h743
