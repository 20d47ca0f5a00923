// Extended interrupt and event controller (EXTI) registers (RM0433 chapter "Extended interrupt and
// event controller (EXTI)"), and the SYSCFG external interrupt configuration registers that route a
// GPIO port to EXTI lines 0..15 (RM0433 chapter "System configuration controller (SYSCFG)"). EXTI
// at 0x58000000, SYSCFG at 0x58000400 (D3 APB4, RM0433 table 8).
// The STM32H743 is single-core: its CPU registers are the "CPU" (C1 in the dual-core parts) set at
// EXTI + 0x80: CPUIMR1 0x80, CPUEMR1 0x84, CPUPR1 0x88 (CMSIS stm32h743xx.h: EXTI_D1_BASE =
// EXTI_BASE + 0x80, EXTI_Core_TypeDef IMR1/EMR1/PR1 at 0x00/0x04/0x08). Lines 0..15 are the GPIO
// lines (configurable events: rising/falling trigger selectable, pending bit in CPUPR1, cleared by
// writing 1). SYSCFG_EXTICR1..4 at SYSCFG + 0x08..0x14 (CMSIS SYSCFG_TypeDef EXTICR[4]), 4 bits
// per line: 0 = port A .. 10 = port K.
#pragma once

#include <cstddef>

#include "boards/stm32h743/registers/reg.hpp"

namespace windhover::boards::stm32h743 {

struct ExtiRegisters {
  Reg32 RTSR1;    // 0x00 rising trigger selection, lines 0..31
  Reg32 FTSR1;    // 0x04 falling trigger selection
  Reg32 SWIER1;   // 0x08 software interrupt event
  Reg32 D3PMR1;   // 0x0C D3 pending mask
  Reg32 D3PCR1L;  // 0x10
  Reg32 D3PCR1H;  // 0x14
  Reg32 reserved0[2];
  Reg32 RTSR2;    // 0x20
  Reg32 FTSR2;    // 0x24
  Reg32 SWIER2;   // 0x28
  Reg32 D3PMR2;   // 0x2C
  Reg32 D3PCR2L;  // 0x30
  Reg32 D3PCR2H;  // 0x34
  Reg32 reserved1[2];
  Reg32 RTSR3;    // 0x40
  Reg32 FTSR3;    // 0x44
  Reg32 SWIER3;   // 0x48
  Reg32 D3PMR3;   // 0x4C
  Reg32 D3PCR3L;  // 0x50
  Reg32 D3PCR3H;  // 0x54
  Reg32 reserved2[10];
  Reg32 CPUIMR1;  // 0x80 CPU interrupt mask: 1 = the line's interrupt reaches the NVIC
  Reg32 CPUEMR1;  // 0x84 CPU event mask
  Reg32 CPUPR1;   // 0x88 CPU pending: set on the selected edge (whatever the mask), write 1 to clear
};
static_assert(offsetof(ExtiRegisters, FTSR1) == 0x04);
static_assert(offsetof(ExtiRegisters, RTSR2) == 0x20);
static_assert(offsetof(ExtiRegisters, RTSR3) == 0x40);
static_assert(offsetof(ExtiRegisters, SWIER3) == 0x48);
static_assert(offsetof(ExtiRegisters, D3PCR3H) == 0x54);
static_assert(offsetof(ExtiRegisters, CPUIMR1) == 0x80);
static_assert(offsetof(ExtiRegisters, CPUEMR1) == 0x84);
static_assert(offsetof(ExtiRegisters, CPUPR1) == 0x88);

struct SyscfgRegisters {
  Reg32 reserved0;  // 0x00
  Reg32 PMCR;       // 0x04 peripheral mode configuration
  Reg32 EXTICR[4];  // 0x08..0x14 EXTICR1..4: line n in EXTICR[n / 4], bits 4 (n % 4) + 3 .. 4 (n % 4)
  Reg32 CFGR;       // 0x18
};
static_assert(offsetof(SyscfgRegisters, PMCR) == 0x04);
static_assert(offsetof(SyscfgRegisters, EXTICR) == 0x08);
static_assert(offsetof(SyscfgRegisters, CFGR) == 0x18);

inline constexpr std::uintptr_t kExtiAddress = 0x58000000U;
inline constexpr std::uintptr_t kSyscfgAddress = 0x58000400U;

namespace exti {
inline constexpr unsigned kGpioLines = 16;  // lines 0..15: one GPIO pin number each
[[nodiscard]] constexpr std::uint32_t line_bit(unsigned line) { return bit(line); }
// SYSCFG_EXTICRx field of a line: register index and the 4-bit field within it.
[[nodiscard]] constexpr unsigned exticr_index(unsigned line) { return line / 4U; }
[[nodiscard]] constexpr Field exticr_field(unsigned line) { return Field{4U * (line % 4U), 4U}; }
}  // namespace exti

}  // namespace windhover::boards::stm32h743
