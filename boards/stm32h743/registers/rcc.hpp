// Reset and clock control (RCC), RM0433 section 8.7 "RCC register description"; base 0x58024400
// (RM0433 table 8, "Register boundary addresses"). Only the registers this board uses are named.
#pragma once

#include <cstddef>

#include "boards/stm32h743/registers/reg.hpp"

namespace windhover::boards::stm32h743 {

struct RccRegisters {
  Reg32 CR;             // 0x000 source control (8.7.2)
  Reg32 HSICFGR;        // 0x004
  Reg32 CRRCR;          // 0x008
  Reg32 CSICFGR;        // 0x00C
  Reg32 CFGR;           // 0x010 clock configuration (8.7.7)
  Reg32 reserved0;      // 0x014
  Reg32 D1CFGR;         // 0x018 domain 1 clock configuration (8.7.8)
  Reg32 D2CFGR;         // 0x01C domain 2 clock configuration (8.7.9)
  Reg32 D3CFGR;         // 0x020 domain 3 clock configuration (8.7.10)
  Reg32 reserved1;      // 0x024
  Reg32 PLLCKSELR;      // 0x028 PLLs clock source selection (8.7.11)
  Reg32 PLLCFGR;        // 0x02C PLLs configuration (8.7.12)
  Reg32 PLL1DIVR;       // 0x030 PLL1 dividers (8.7.13)
  Reg32 PLL1FRACR;      // 0x034
  Reg32 PLL2DIVR;       // 0x038
  Reg32 PLL2FRACR;      // 0x03C
  Reg32 PLL3DIVR;       // 0x040
  Reg32 PLL3FRACR;      // 0x044
  Reg32 reserved2;      // 0x048
  Reg32 D1CCIPR;        // 0x04C
  Reg32 D2CCIP1R;       // 0x050 domain 2 kernel clock configuration (8.7.20): FDCANSEL
  Reg32 D2CCIP2R;       // 0x054
  Reg32 D3CCIPR;        // 0x058
  Reg32 reserved3[30];  // 0x05C..0x0D0
  Reg32 AHB3ENR;        // 0x0D4
  Reg32 AHB1ENR;        // 0x0D8 DMA1, DMA2 clocks (8.7.41)
  Reg32 AHB2ENR;        // 0x0DC
  Reg32 AHB4ENR;        // 0x0E0 GPIO clocks (8.7.43)
  Reg32 APB3ENR;        // 0x0E4
  Reg32 APB1LENR;       // 0x0E8
  Reg32 APB1HENR;       // 0x0EC FDCAN clock (8.7.47)
  Reg32 APB2ENR;        // 0x0F0 TIM1 clock (8.7.48)
  Reg32 APB4ENR;        // 0x0F4 SYSCFG clock (8.7.49)
};
static_assert(offsetof(RccRegisters, CFGR) == 0x010);
static_assert(offsetof(RccRegisters, D1CFGR) == 0x018);
static_assert(offsetof(RccRegisters, PLLCKSELR) == 0x028);
static_assert(offsetof(RccRegisters, PLL1DIVR) == 0x030);
static_assert(offsetof(RccRegisters, D2CCIP1R) == 0x050);
static_assert(offsetof(RccRegisters, AHB3ENR) == 0x0D4);
static_assert(offsetof(RccRegisters, AHB4ENR) == 0x0E0);
static_assert(offsetof(RccRegisters, APB1HENR) == 0x0EC);
static_assert(offsetof(RccRegisters, APB4ENR) == 0x0F4);

inline constexpr std::uintptr_t kRccAddress = 0x58024400U;

namespace rcc {
// RCC_CR
inline constexpr std::uint32_t kCrHseOn = bit(16);
inline constexpr std::uint32_t kCrHseRdy = bit(17);
inline constexpr std::uint32_t kCrHseByp = bit(18);
inline constexpr std::uint32_t kCrPll1On = bit(24);
inline constexpr std::uint32_t kCrPll1Rdy = bit(25);
// RCC_CFGR
inline constexpr Field kCfgrSw{0, 3};   // system clock switch: 3 = pll1_p_ck
inline constexpr Field kCfgrSws{3, 3};  // system clock switch status
inline constexpr std::uint32_t kSwPll1 = 3U;
// RCC_D1CFGR
inline constexpr Field kD1cfgrHpre{0, 4};    // AHB (rcc_hclk) prescaler: 0b1000 = /2
inline constexpr Field kD1cfgrD1ppre{4, 3};  // APB3: 0b100 = /2
inline constexpr Field kD1cfgrD1cpre{8, 4};  // D1 core (sys_ck) prescaler: 0 = /1
// RCC_D2CFGR
inline constexpr Field kD2cfgrD2ppre1{4, 3};  // APB1
inline constexpr Field kD2cfgrD2ppre2{8, 3};  // APB2
// RCC_D3CFGR
inline constexpr Field kD3cfgrD3ppre{4, 3};  // APB4
inline constexpr std::uint32_t kHpreDiv2 = 0b1000U;
inline constexpr std::uint32_t kPpreDiv2 = 0b100U;
// RCC_PLLCKSELR
inline constexpr Field kPllckselrPllsrc{0, 2};  // 2 = HSE
inline constexpr Field kPllckselrDivm1{4, 6};
inline constexpr std::uint32_t kPllsrcHse = 2U;
// RCC_PLLCFGR
inline constexpr std::uint32_t kPllcfgrPll1Fracen = bit(0);
inline constexpr std::uint32_t kPllcfgrPll1Vcosel = bit(1);  // 0 = wide VCO range (192-960 MHz)
inline constexpr Field kPllcfgrPll1Rge{2, 2};                // input frequency range: 2 = 4-8 MHz
inline constexpr std::uint32_t kPllcfgrDivp1En = bit(16);
inline constexpr std::uint32_t kPllcfgrDivq1En = bit(17);
inline constexpr std::uint32_t kPllcfgrDivr1En = bit(18);
// RCC_PLL1DIVR: each field holds the divider (or multiplier) minus one
inline constexpr Field kPll1divrDivn1{0, 9};
inline constexpr Field kPll1divrDivp1{9, 7};
inline constexpr Field kPll1divrDivq1{16, 7};
inline constexpr Field kPll1divrDivr1{24, 7};
// RCC_D2CCIP1R
inline constexpr Field kD2ccip1rFdcansel{28, 2};  // 0 = hse_ck, 1 = pll1_q_ck, 2 = pll2_q_ck
inline constexpr std::uint32_t kFdcanselPll1Q = 1U;
// Enable bits
// DMAMUX1 has no RCC enable bit of its own (none in ST's CMSIS header either).
inline constexpr std::uint32_t kAhb1enrDma1En = bit(0);
inline constexpr std::uint32_t kAhb1enrDma2En = bit(1);
inline constexpr std::uint32_t kApb1henrFdcanEn = bit(8);
inline constexpr std::uint32_t kApb2enrTim1En = bit(0);
inline constexpr std::uint32_t kApb4enrSyscfgEn = bit(1);
[[nodiscard]] constexpr std::uint32_t ahb4enr_gpio_en(unsigned port) { return bit(port); }  // A = 0 .. K = 10
}  // namespace rcc

}  // namespace windhover::boards::stm32h743
