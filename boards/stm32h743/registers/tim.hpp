// Advanced-control timer TIM1 (RM0433 section 38, 38.4 "TIM1/TIM8 registers"); TIM1 at
// 0x40010000 (RM0433 table 8), on APB2.
#pragma once

#include <array>
#include <cstddef>

#include "boards/stm32h743/registers/reg.hpp"

namespace windhover::boards::stm32h743 {

struct AdvancedTimerRegisters {
  Reg32 CR1;     // 0x00 CEN bit 0, ARPE bit 7
  Reg32 CR2;     // 0x04
  Reg32 SMCR;    // 0x08
  Reg32 DIER;    // 0x0C DMA/interrupt enable: UDE bit 8
  Reg32 SR;      // 0x10
  Reg32 EGR;     // 0x14 UG bit 0
  Reg32 CCMR1;   // 0x18 channels 1, 2 output compare mode
  Reg32 CCMR2;   // 0x1C channels 3, 4
  Reg32 CCER;    // 0x20 capture/compare enable: CCxE at bit 4(x-1)
  Reg32 CNT;     // 0x24
  Reg32 PSC;     // 0x28 prescaler: counter clock = timer clock / (PSC + 1)
  Reg32 ARR;     // 0x2C auto-reload: period = ARR + 1 counts
  Reg32 RCR;     // 0x30
  Reg32 CCR[4];  // 0x34..0x40 compare values of channels 1..4
  Reg32 BDTR;    // 0x44 break and dead-time: MOE bit 15 (main output enable)
  Reg32 DCR;     // 0x48 DMA control: DBA (base register) bits 4:0, DBL (burst length - 1) bits 12:8
  Reg32 DMAR;    // 0x4C DMA address for burst: each access goes to register DBA + n of the burst
};
static_assert(offsetof(AdvancedTimerRegisters, CCMR1) == 0x18);
static_assert(offsetof(AdvancedTimerRegisters, CCER) == 0x20);
static_assert(offsetof(AdvancedTimerRegisters, PSC) == 0x28);
static_assert(offsetof(AdvancedTimerRegisters, CCR) == 0x34);
static_assert(offsetof(AdvancedTimerRegisters, BDTR) == 0x44);
static_assert(offsetof(AdvancedTimerRegisters, DCR) == 0x48);
static_assert(offsetof(AdvancedTimerRegisters, DMAR) == 0x4C);

inline constexpr std::uintptr_t kTim1Address = 0x40010000U;

namespace tim {
inline constexpr std::uint32_t kCr1Cen = bit(0);
inline constexpr std::uint32_t kCr1Arpe = bit(7);
inline constexpr std::uint32_t kEgrUg = bit(0);
inline constexpr std::uint32_t kBdtrMoe = bit(15);
inline constexpr std::uint32_t kDierUde = bit(8);  // a DMA request on each update event
// TIMx_DCR, DMA burst (RM0433 38.3.26): an update request makes DBL + 1 transfers through DMAR,
// to the registers DBA, DBA + 1, ... (DBA in 32-bit words from CR1).
inline constexpr Field kDcrDba{0, 5};
inline constexpr Field kDcrDbl{8, 5};
// CCMRx output compare, per channel within the register: OCxPE at bit 3 (+8), OCxM[2:0] at 6:4
// (+8) and OCxM[3] at bit 16 (+8). PWM mode 1 = 0b0110.
inline constexpr std::uint32_t kOcPreloadEnable = bit(3);
inline constexpr std::uint32_t kOcModePwm1 = 0b110U << 4;
[[nodiscard]] constexpr std::uint32_t ccmr_output_pwm1(unsigned channel_in_register) {
  return (kOcModePwm1 | kOcPreloadEnable) << (8U * channel_in_register);
}
[[nodiscard]] constexpr std::uint32_t ccmr_output_mask(unsigned channel_in_register) {
  return (0xFFU << (8U * channel_in_register)) | (bit(16) << (8U * channel_in_register));
}
[[nodiscard]] constexpr std::uint32_t ccer_enable(unsigned channel) { return bit(4U * channel); }  // channel 0..3

// The counter clock and period of TIM1 in PWM mode: what PWM and DShot each work out from their
// own configuration (drivers/pwm_output.hpp, drivers/dshot_output.hpp).
struct PwmModeTiming {
  std::uint32_t prescaler{0};      // PSC: counter clock = timer clock / (PSC + 1)
  std::uint32_t period_counts{0};  // ARR + 1
};

// TIM1 channels 1-4 in PWM mode 1 with preloaded compare registers (RM0433 38.3.11), outputs
// active high, started with `compare` in CCR1..CCR4. The counter is stopped while it is set up
// (edge-aligned, up-counting); UG loads PSC, ARR and the compare values before it runs again.
// DIER and DCR are left as they are: the caller's (DShot's DMA burst).
inline void configure_tim1_pwm_mode1(AdvancedTimerRegisters& t, const PwmModeTiming& timing,
                                     const std::array<std::uint32_t, 4>& compare) {
  t.CR1 = 0U;
  t.PSC = timing.prescaler;
  t.ARR = timing.period_counts - 1U;
  // Channels 1, 2 in CCMR1 and 3, 4 in CCMR2.
  modify(t.CCMR1, ccmr_output_mask(0) | ccmr_output_mask(1), ccmr_output_pwm1(0) | ccmr_output_pwm1(1));
  modify(t.CCMR2, ccmr_output_mask(0) | ccmr_output_mask(1), ccmr_output_pwm1(0) | ccmr_output_pwm1(1));
  for (std::size_t i = 0; i < compare.size(); ++i) {
    t.CCR[i] = compare[i];
  }
  t.CCER = ccer_enable(0) | ccer_enable(1) | ccer_enable(2) | ccer_enable(3);
  t.BDTR = t.BDTR | kBdtrMoe;  // advanced timers drive their outputs only with MOE
  t.EGR = kEgrUg;
  t.CR1 = kCr1Arpe | kCr1Cen;
}
}  // namespace tim

}  // namespace windhover::boards::stm32h743
