// CMSDK APB timer (Arm Cortex-M System Design Kit TRM, DDI 0479, 3.4 "APB timer"): a 32-bit down
// counter clocked by PCLK. On the MPS2 AN500 timer 0 is at 0x40000000 with PCLK = SYSCLK = 25 MHz
// (AN500 "Memory map"; qemu hw/arm/mps2.c). Under `qemu -icount shift=0` virtual time advances
// 1 ns per instruction, so one tick of this timer is 40 instructions.
#pragma once

#include <cstdint>

#include "boards/common/cortex_m/core_registers.hpp"

namespace windhover::boards::mps2 {

struct CmsdkTimerRegisters {
  cortex_m::Reg32 CTRL;       // 0x00: EN bit 0, external input enable bit 1, external clock bit 2, IRQ enable bit 3
  cortex_m::Reg32 VALUE;      // 0x04: current value (counts down)
  cortex_m::Reg32 RELOAD;     // 0x08
  cortex_m::Reg32 INTSTATUS;  // 0x0C: read status, write 1 to clear
};

inline constexpr std::uintptr_t kTimer0Address = 0x40000000U;
inline constexpr std::uint32_t kTimerCtrlEnable = 1U << 0;
inline constexpr std::uint32_t kPclkHz = 25'000'000U;

// Free-running tick counter (counts up, wraps after 2^32 ticks = 171 s).
class TickCounter {
 public:
  void start() {
    CmsdkTimerRegisters& timer = cortex_m::at<CmsdkTimerRegisters>(kTimer0Address);
    timer.CTRL = 0U;
    timer.RELOAD = 0xFFFFFFFFU;
    timer.VALUE = 0xFFFFFFFFU;
    timer.CTRL = kTimerCtrlEnable;
  }
  [[nodiscard]] static std::uint32_t ticks() {
    return 0xFFFFFFFFU - cortex_m::at<CmsdkTimerRegisters>(kTimer0Address).VALUE;
  }
};

}  // namespace windhover::boards::mps2
