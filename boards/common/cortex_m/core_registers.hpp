// Cortex-M7 core peripherals used by the boards: System Control Block, SysTick, NVIC, DWT and the
// debug exception and monitor control register. Addresses and bit positions from the Armv7-M
// Architecture Reference Manual (DDI 0403E): B3.2 System Control Space, B3.3 SysTick, B3.4 NVIC,
// C1.8 DWT, C1.6.5 DEMCR; cache maintenance from B2.2.7 and the Cortex-M7 TRM (DDI 0489) 4.3.
// Written from the manuals; no CMSIS.
#pragma once

#include <cstddef>
#include <cstdint>

namespace windhover::boards::cortex_m {

using Reg32 = volatile std::uint32_t;

// SCB, 0xE000ED00 (ARMv7-M B3.2.2).
struct ScbRegisters {
  Reg32 CPUID;          // 0x00
  Reg32 ICSR;           // 0x04
  Reg32 VTOR;           // 0x08 vector table offset
  Reg32 AIRCR;          // 0x0C
  Reg32 SCR;            // 0x10
  Reg32 CCR;            // 0x14 configuration and control: IC bit 17, DC bit 16
  Reg32 SHPR[3];        // 0x18..0x20 system handler priorities
  Reg32 SHCSR;          // 0x24
  Reg32 CFSR;           // 0x28 configurable fault status
  Reg32 HFSR;           // 0x2C
  Reg32 DFSR;           // 0x30
  Reg32 MMFAR;          // 0x34
  Reg32 BFAR;           // 0x38
  Reg32 AFSR;           // 0x3C
  Reg32 reserved0[18];  // 0x40..0x84 feature registers
  Reg32 CPACR;          // 0x88 coprocessor access control: CP10 bits 21:20, CP11 bits 23:22
  Reg32 reserved1[93];  // 0x8C..0x1FC
  Reg32 STIR;           // 0x200 (0xE000EF00)
  Reg32 reserved2[15];
  Reg32 MVFR0;  // 0x240
  Reg32 MVFR1;
  Reg32 MVFR2;
  Reg32 reserved3;
  Reg32 ICIALLU;  // 0x250 invalidate all instruction caches to PoU
  Reg32 reserved4;
  Reg32 ICIMVAU;  // 0x258
  Reg32 DCIMVAC;  // 0x25C
  Reg32 DCISW;    // 0x260 invalidate data cache by set/way
  Reg32 DCCMVAU;
  Reg32 DCCMVAC;
  Reg32 DCCSW;
  Reg32 DCCIMVAC;
  Reg32 DCCISW;
};
static_assert(offsetof(ScbRegisters, CCR) == 0x14);
static_assert(offsetof(ScbRegisters, CPACR) == 0x88);
static_assert(offsetof(ScbRegisters, STIR) == 0x200);
static_assert(offsetof(ScbRegisters, ICIALLU) == 0x250);
static_assert(offsetof(ScbRegisters, DCISW) == 0x260);

inline constexpr std::uintptr_t kScbAddress = 0xE000ED00U;
inline constexpr std::uint32_t kScbCcrDcBit = 1U << 16;          // data cache enable
inline constexpr std::uint32_t kScbCcrIcBit = 1U << 17;          // instruction cache enable
inline constexpr std::uint32_t kCpacrCp10Cp11Full = 0xFU << 20;  // full access to the FPU (CP10, CP11)

// Cache size identification (ARMv7-M B4.8): CCSIDR at 0xE000ED80, CSSELR at 0xE000ED84.
inline constexpr std::uintptr_t kCcsidrAddress = 0xE000ED80U;
inline constexpr std::uintptr_t kCsselrAddress = 0xE000ED84U;

// SysTick, 0xE000E010 (ARMv7-M B3.3.2): a 24-bit down counter.
struct SysTickRegisters {
  Reg32 CSR;  // control and status: ENABLE bit 0, TICKINT bit 1, CLKSOURCE bit 2, COUNTFLAG bit 16
  Reg32 RVR;  // reload value, 24 bits
  Reg32 CVR;  // current value (write clears)
  Reg32 CALIB;
};
static_assert(sizeof(SysTickRegisters) == 0x10);
inline constexpr std::uintptr_t kSysTickAddress = 0xE000E010U;
inline constexpr std::uint32_t kSysTickCsrEnable = 1U << 0;
inline constexpr std::uint32_t kSysTickCsrTickInt = 1U << 1;
inline constexpr std::uint32_t kSysTickCsrClkSourceCpu = 1U << 2;
inline constexpr std::uint32_t kSysTickMaxReload = 0x00FFFFFFU;

// NVIC, 0xE000E100 (ARMv7-M B3.4.3).
struct NvicRegisters {
  Reg32 ISER[16];  // 0x000 set-enable
  Reg32 reserved0[16];
  Reg32 ICER[16];  // 0x080 clear-enable
  Reg32 reserved1[16];
  Reg32 ISPR[16];  // 0x100 set-pending
  Reg32 reserved2[16];
  Reg32 ICPR[16];  // 0x180 clear-pending
  Reg32 reserved3[16];
  Reg32 IABR[16];  // 0x200 active
  Reg32 reserved4[48];
  volatile std::uint8_t IPR[496];  // 0x300 priority, one byte per interrupt
};
static_assert(offsetof(NvicRegisters, ICER) == 0x080);
static_assert(offsetof(NvicRegisters, IPR) == 0x300);
inline constexpr std::uintptr_t kNvicAddress = 0xE000E100U;

// DWT, 0xE0001000 (ARMv7-M C1.8.7) and DEMCR 0xE000EDFC (C1.6.5).
struct DwtRegisters {
  Reg32 CTRL;    // CYCCNTENA bit 0
  Reg32 CYCCNT;  // cycle counter, wraps at 2^32
};
inline constexpr std::uintptr_t kDwtAddress = 0xE0001000U;
inline constexpr std::uintptr_t kDwtLarAddress = 0xE0001FB0U;  // CoreSight lock access (Cortex-M7 TRM)
inline constexpr std::uint32_t kDwtLarUnlockKey = 0xC5ACCE55U;
inline constexpr std::uint32_t kDwtCtrlCycCntEna = 1U << 0;
inline constexpr std::uintptr_t kDemcrAddress = 0xE000EDFCU;
inline constexpr std::uint32_t kDemcrTrcEna = 1U << 24;  // enables DWT and ITM

template <typename Registers>
[[nodiscard]] inline Registers& at(std::uintptr_t address) {
  return *reinterpret_cast<Registers*>(address);  // NOLINT: memory-mapped registers
}
[[nodiscard]] inline Reg32& reg32_at(std::uintptr_t address) { return *reinterpret_cast<Reg32*>(address); }

// Data and instruction barriers (ARMv7-M A7.7.33, A7.7.35).
inline void dsb() { asm volatile("dsb 0xF" ::: "memory"); }
inline void isb() { asm volatile("isb 0xF" ::: "memory"); }
inline void wait_for_interrupt() { asm volatile("wfi" ::: "memory"); }
inline void enable_interrupts() { asm volatile("cpsie i" ::: "memory"); }
inline void disable_interrupts() { asm volatile("cpsid i" ::: "memory"); }

// Full access to CP10/CP11 (the FPU). Must run before any floating-point instruction.
inline void enable_fpu() {
  ScbRegisters& scb = at<ScbRegisters>(kScbAddress);
  scb.CPACR = scb.CPACR | kCpacrCp10Cp11Full;
  dsb();
  isb();
}

// Starts the DWT cycle counter; false if the core has none (CYCCNT does not advance).
bool start_cycle_counter();
[[nodiscard]] inline std::uint32_t cycle_count() { return at<DwtRegisters>(kDwtAddress).CYCCNT; }

// Enables the instruction and data caches (invalidating them first), Cortex-M7 TRM 4.3.
void enable_caches();

// Interrupt n of the device (IRQn >= 0): priority (0 = highest; the top bits count) and enable.
void nvic_enable(unsigned irq, std::uint8_t priority);

}  // namespace windhover::boards::cortex_m
