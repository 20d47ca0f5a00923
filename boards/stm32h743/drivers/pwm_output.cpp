#include "boards/stm32h743/drivers/pwm_output.hpp"

namespace windhover::boards::stm32h743 {

bool TimerPwmOutput::start(const PwmConfig& config) {
  const std::optional<PwmTiming> timing = pwm_timing(config);
  if (!timing) {
    return false;
  }
  config_ = config;
  timing_ = *timing;
  compare_.fill(pwm_compare(config_, timing_, 0, false));  // the disarmed pulse until the first write()
  tim::configure_tim1_pwm_mode1(tim_, {timing_.prescaler, timing_.period_counts}, compare_);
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
