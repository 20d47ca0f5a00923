#include "boards/stm32h743/drivers/pwm_output.hpp"

namespace windhover::boards::stm32h743 {

bool TimerPwmOutput::start(const PwmConfig& config) {
  const std::optional<PwmTiming> timing = pwm_timing(config);
  if (!timing) {
    return false;
  }
  config_ = config;
  timing_ = *timing;
  tim_.CR1 = 0U;  // counter off while configuring; edge-aligned, up-counting
  tim_.PSC = timing_.prescaler;
  tim_.ARR = timing_.period_counts - 1U;
  // Channels 1, 2 in CCMR1 and 3, 4 in CCMR2: PWM mode 1 with preload.
  modify(tim_.CCMR1, tim::ccmr_output_mask(0) | tim::ccmr_output_mask(1),
         tim::ccmr_output_pwm1(0) | tim::ccmr_output_pwm1(1));
  modify(tim_.CCMR2, tim::ccmr_output_mask(0) | tim::ccmr_output_mask(1),
         tim::ccmr_output_pwm1(0) | tim::ccmr_output_pwm1(1));
  write(hal::EscCommand{});
  tim_.CCER = tim::ccer_enable(0) | tim::ccer_enable(1) | tim::ccer_enable(2) | tim::ccer_enable(3);  // active high
  tim_.BDTR = tim_.BDTR | tim::kBdtrMoe;  // advanced timers drive their outputs only with MOE
  tim_.EGR = tim::kEgrUg;                 // load PSC, ARR and the compare values now
  tim_.CR1 = tim::kCr1Arpe | tim::kCr1Cen;
  started_ = true;
  return true;
}

void TimerPwmOutput::write(const hal::EscCommand& command) {
  for (std::size_t i = 0; i < hal::kEscCount; ++i) {
    compare_[i] = pwm_compare(config_, timing_, command.raw[i], command.armed);
    tim_.CCR[i] = compare_[i];
  }
}

}  // namespace windhover::boards::stm32h743
