// ESC output as timer PWM (the HAL EscOutput contract, hal/esc_output.hpp): TIM1 channels 1-4 in
// PWM mode 1 (RM0433 38.3.11), one pulse per frame, pulse width from the command:
//   armed:     min_pulse_us + raw * (max_pulse_us - min_pulse_us) / 8191   (raw clamped to 0..8191)
//   disarmed:  disarmed_pulse_us on every channel (ESCs read it as "motor stopped")
// The compare values are preloaded (OCxPE), so a new command takes effect at the next frame,
// never in the middle of a pulse. DShot600 on the same timer and pins is drivers/dshot_output.hpp
// (compare values per bit, written by DMA bursts into TIMx_DMAR).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "boards/stm32h743/registers/tim.hpp"
#include "hal/esc_output.hpp"

namespace windhover::boards::stm32h743 {

struct PwmConfig {
  std::uint32_t timer_clock_hz{240'000'000U};  // TIM1 kernel clock (2 x APB2)
  std::uint32_t frame_rate_hz{400U};
  std::uint32_t min_pulse_us{1000U};
  std::uint32_t max_pulse_us{2000U};
  std::uint32_t disarmed_pulse_us{1000U};
};

struct PwmTiming {
  std::uint32_t prescaler{0};      // PSC: counter clock = timer clock / (PSC + 1)
  std::uint32_t period_counts{0};  // ARR + 1
  std::uint32_t counts_per_us{0};
};

// The finest counter clock that is a whole number of counts per microsecond and keeps the
// period within the 16-bit auto-reload register. nullopt if there is none.
[[nodiscard]] constexpr std::optional<PwmTiming> pwm_timing(const PwmConfig& c) {
  if (c.frame_rate_hz == 0U || c.timer_clock_hz < 1'000'000U || c.max_pulse_us <= c.min_pulse_us ||
      1'000'000U % c.frame_rate_hz != 0U) {
    return std::nullopt;
  }
  const std::uint32_t period_us = 1'000'000U / c.frame_rate_hz;
  if (c.max_pulse_us >= period_us || c.disarmed_pulse_us >= period_us) {
    return std::nullopt;
  }
  const std::uint32_t timer_mhz = c.timer_clock_hz / 1'000'000U;
  for (std::uint32_t counts_per_us = timer_mhz; counts_per_us >= 1U; --counts_per_us) {
    if (timer_mhz % counts_per_us != 0U || c.timer_clock_hz % 1'000'000U != 0U) {
      continue;
    }
    const std::uint64_t period = static_cast<std::uint64_t>(period_us) * counts_per_us;
    const std::uint32_t prescaler = timer_mhz / counts_per_us - 1U;
    if (period <= 65536U && prescaler <= 0xFFFFU) {
      return PwmTiming{prescaler, static_cast<std::uint32_t>(period), counts_per_us};
    }
  }
  return std::nullopt;
}

// Compare value (CCRx) of one channel.
[[nodiscard]] constexpr std::uint32_t pwm_compare(const PwmConfig& c, const PwmTiming& t, std::int16_t raw,
                                                  bool armed) {
  if (!armed) {
    return c.disarmed_pulse_us * t.counts_per_us;
  }
  const std::uint32_t clamped = raw < 0 ? 0U : raw > 8191 ? 8191U : static_cast<std::uint32_t>(raw);
  const std::uint32_t min_counts = c.min_pulse_us * t.counts_per_us;
  const std::uint32_t span_counts = (c.max_pulse_us - c.min_pulse_us) * t.counts_per_us;
  return min_counts + (clamped * span_counts + 8191U / 2U) / 8191U;  // rounded to the nearest count
}

class TimerPwmOutput {
 public:
  explicit TimerPwmOutput(AdvancedTimerRegisters& timer) : tim_(timer) {}

  // Configures channels 1-4 and starts the counter with the disarmed pulse on every channel.
  [[nodiscard]] bool start(const PwmConfig& config);
  void write(const hal::EscCommand& command);
  [[nodiscard]] const std::array<std::uint32_t, hal::kEscCount>& last_compare() const { return compare_; }

 private:
  AdvancedTimerRegisters& tim_;
  PwmConfig config_{};
  PwmTiming timing_{};
  std::array<std::uint32_t, hal::kEscCount> compare_{};
  bool started_{false};
};

static_assert(hal::EscOutput<TimerPwmOutput>);

}  // namespace windhover::boards::stm32h743
