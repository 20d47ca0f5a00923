// The board's MonotonicClock (hal/clock.hpp): the DWT cycle counter (CYCCNT, 32 bits at the CPU
// clock, wrapping every 8.9 s at 480 MHz) extended to 64 bits in software, and SysTick at the loop
// rate as the periodic wake-up. sleep_until_ns() sleeps (WFI) through whole ticks and spins on
// the cycle counter for the last part, so a step starts within a few cycles of its deadline
// whatever the phase between the tick and the loop's deadlines.
// Thread mode only: now_ns() must be called at least once per wrap (the loop calls it every step);
// the SysTick handler only counts ticks.
#pragma once

#include <cstdint>

namespace windhover::boards::stm32h743 {

class CycleClock {
 public:
  // Starts DWT CYCCNT and SysTick (processor clock, interrupt every tick_hz); false if the core
  // has no cycle counter or the reload does not fit SysTick's 24 bits.
  [[nodiscard]] bool start(std::uint32_t cpu_hz, std::uint32_t tick_hz);

  [[nodiscard]] std::uint64_t now_ns();
  void sleep_until_ns(std::uint64_t deadline_ns);

  [[nodiscard]] std::uint64_t cycles();
  [[nodiscard]] std::uint32_t cpu_hz() const { return cpu_hz_; }

  // Called from SysTick_Handler.
  static void on_tick();
  [[nodiscard]] static std::uint32_t ticks();

 private:
  std::uint32_t cpu_hz_{1};
  std::uint64_t tick_ns_{1'000'000U};
  std::uint32_t last_cyccnt_{0};
  std::uint64_t high_{0};
};

}  // namespace windhover::boards::stm32h743
