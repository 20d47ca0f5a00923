// A microsecond busy wait on the DWT cycle counter (CYCCNT, started by CycleClock::start(),
// cycle_clock.hpp): the `Delay` of Icm42688 (MicrosecondDelay). Only start-up uses it (1 ms after
// the soft reset, 45 ms of gyro start-up); the loop never waits.
// The counter is a template parameter so the host tests run the same code on a counter in memory;
// the image uses CycleDelay, which reads CYCCNT.
#pragma once

#include <cstdint>

#include "boards/common/cortex_m/core_registers.hpp"

namespace windhover::boards::stm32h743 {

// DWT CYCCNT (ARMv7-M C1.8.8): 32 bits at the CPU clock.
struct DwtCycleCounter {
  [[nodiscard]] std::uint32_t read() const { return cortex_m::cycle_count(); }
};

template <typename Counter>
struct BasicCycleDelay {
  Counter counter{};
  std::uint32_t cpu_hz{0};

  // At least `us` microseconds (rounded up to whole cycles). Waits of any length: the cycle
  // count is split into chunks of at most 2^31 cycles (4.4 s at 480 MHz), each measured with
  // modulo-2^32 differences so the counter wrapping does not matter.
  void delay_us(std::uint32_t us) {
    std::uint64_t remaining = (static_cast<std::uint64_t>(us) * cpu_hz + 999'999U) / 1'000'000U;
    while (remaining > 0U) {
      const std::uint32_t chunk = remaining > 0x8000'0000U ? 0x8000'0000U : static_cast<std::uint32_t>(remaining);
      const std::uint32_t start = counter.read();
      while (counter.read() - start < chunk) {
      }
      remaining -= chunk;
    }
  }
};

using CycleDelay = BasicCycleDelay<DwtCycleCounter>;

}  // namespace windhover::boards::stm32h743
