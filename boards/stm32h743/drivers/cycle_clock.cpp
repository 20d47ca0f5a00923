#include "boards/stm32h743/drivers/cycle_clock.hpp"

#include "boards/common/cortex_m/core_registers.hpp"

namespace windhover::boards::stm32h743 {
namespace {
volatile std::uint32_t g_ticks = 0;
}  // namespace

namespace cm = cortex_m;

bool CycleClock::start(std::uint32_t cpu_hz, std::uint32_t tick_hz) {
  cpu_hz_ = cpu_hz;
  const std::uint32_t reload = cpu_hz / tick_hz - 1U;
  if (tick_hz == 0U || reload > cm::kSysTickMaxReload || !cm::start_cycle_counter()) {
    return false;
  }
  tick_ns_ = 1'000'000'000ULL / tick_hz;
  last_cyccnt_ = cm::cycle_count();
  high_ = 0;
  cm::SysTickRegisters& systick = cm::at<cm::SysTickRegisters>(cm::kSysTickAddress);
  systick.CSR = 0U;
  systick.RVR = reload;
  systick.CVR = 0U;
  systick.CSR = cm::kSysTickCsrEnable | cm::kSysTickCsrTickInt | cm::kSysTickCsrClkSourceCpu;
  return true;
}

std::uint64_t CycleClock::cycles() {
  const std::uint32_t now = cm::cycle_count();
  if (now < last_cyccnt_) {
    high_ += 1ULL << 32;  // wrapped since the last read
  }
  last_cyccnt_ = now;
  return high_ | now;
}

std::uint64_t CycleClock::now_ns() {
  const std::uint64_t c = cycles();
  // ns = c * 1e9 / f without overflow for 2^64 cycles: whole seconds and the rest apart.
  const std::uint64_t seconds = c / cpu_hz_;
  const std::uint64_t rest = c % cpu_hz_;
  return seconds * 1'000'000'000ULL + rest * 1'000'000'000ULL / cpu_hz_;
}

void CycleClock::sleep_until_ns(std::uint64_t deadline_ns) {
  for (std::uint64_t now = now_ns(); now < deadline_ns; now = now_ns()) {
    if (deadline_ns - now > tick_ns_) {
      cm::wait_for_interrupt();  // the next SysTick (or any interrupt) wakes the core
    }
  }
}

void CycleClock::on_tick() { g_ticks = g_ticks + 1U; }
std::uint32_t CycleClock::ticks() { return g_ticks; }

}  // namespace windhover::boards::stm32h743
