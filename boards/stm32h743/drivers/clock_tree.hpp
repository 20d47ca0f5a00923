// Clock tree of the STM32H743 (RM0433 section 8.5 "RCC functional description", figure 49):
// HSE crystal -> PLL1 (DIVM1, DIVN1, DIVP1, DIVQ1) -> sys_ck (pll1_p_ck) -> D1CPRE -> CPU,
// HPRE -> AHB/AXI, D1PPRE/D2PPRE1/D2PPRE2/D3PPRE -> APB3/APB1/APB2/APB4; pll1_q_ck -> FDCAN
// kernel clock (RCC_D2CCIP1R.FDCANSEL). plan_clock() checks a request against the limits of the
// datasheet (DS12110 rev. 8, table 23 "General operating conditions"; RM0433 8.7.12 PLL ranges)
// and computes every register value; apply_clock_plan() programs them in RM0433's order
// (5.4 voltage scaling before the frequency goes up, 4.3.8 flash wait states before the switch).
#pragma once

#include <cstdint>

#include "boards/stm32h743/registers/pwr_flash.hpp"
#include "boards/stm32h743/registers/rcc.hpp"

namespace windhover::boards::stm32h743 {

struct ClockRequest {
  std::uint32_t hse_hz{8'000'000U};
  std::uint32_t pll1_m{2};    // DIVM1: reference = hse / m (1..63)
  std::uint32_t pll1_n{240};  // DIVN1: VCO = reference * n (4..512)
  std::uint32_t pll1_p{2};    // DIVP1: sys_ck = VCO / p (even, 2..128)
  std::uint32_t pll1_q{12};   // DIVQ1: pll1_q_ck = VCO / q (1..128) -> FDCAN kernel clock
  bool hse_bypass{false};     // true: an external clock on OSC_IN instead of a crystal
};

enum class ClockError : std::uint8_t {
  kNone = 0,
  kHseOutOfRange,        // HSE crystal 4..48 MHz (DS12110 table 41)
  kDividerOutOfRange,    // M, N, P or Q outside its register's range, or P odd
  kReferenceOutOfRange,  // PLL input (hse / m) outside 1..16 MHz
  kVcoOutOfRange,        // wide VCO 192..960 MHz (revision V; revision Y stops at 836 MHz)
  kCpuTooFast,           // above 480 MHz (VOS0, revision V)
  kTimeout,              // apply: a ready flag never came
};

struct ClockPlan {
  ClockError error{ClockError::kNone};
  std::uint32_t reference_hz{0};
  std::uint32_t vco_hz{0};
  std::uint32_t cpu_hz{0};    // sys_ck / D1CPRE (1)
  std::uint32_t ahb_hz{0};    // / HPRE (2): AXI, AHB1..4; max 240 MHz
  std::uint32_t apb_hz{0};    // every APB / 2; max 120 MHz
  std::uint32_t timer_hz{0};  // APB1/APB2 timer kernel clock: 2 x APB when the APB prescaler is not 1
  std::uint32_t fdcan_kernel_hz{0};
  bool overdrive{false};              // VOS0 (SYSCFG_PWRCR.ODEN): needed above 400 MHz
  std::uint32_t flash_latency{0};     // FLASH_ACR.LATENCY wait states (RM0433 table 17)
  std::uint32_t flash_wrhighfreq{0};  // FLASH_ACR.WRHIGHFREQ
  // Register values
  std::uint32_t pllckselr{0};
  std::uint32_t pllcfgr{0};
  std::uint32_t pll1divr{0};
  std::uint32_t pll_input_range{0};  // PLL1RGE

  [[nodiscard]] constexpr bool ok() const { return error == ClockError::kNone; }
};

[[nodiscard]] constexpr ClockPlan plan_clock(const ClockRequest& r) {
  ClockPlan p;
  if (r.hse_hz < 4'000'000U || r.hse_hz > 48'000'000U) {
    p.error = ClockError::kHseOutOfRange;
    return p;
  }
  if (r.pll1_m < 1U || r.pll1_m > 63U || r.pll1_n < 4U || r.pll1_n > 512U || r.pll1_p < 2U || r.pll1_p > 128U ||
      (r.pll1_p % 2U) != 0U || r.pll1_q < 1U || r.pll1_q > 128U) {
    p.error = ClockError::kDividerOutOfRange;  // DIVP1: odd values are not allowed (RM0433 8.7.13)
    return p;
  }
  p.reference_hz = r.hse_hz / r.pll1_m;
  if (p.reference_hz < 1'000'000U || p.reference_hz > 16'000'000U) {
    p.error = ClockError::kReferenceOutOfRange;
    return p;
  }
  // PLL1RGE: 0 = 1-2 MHz, 1 = 2-4 MHz, 2 = 4-8 MHz, 3 = 8-16 MHz.
  p.pll_input_range = p.reference_hz < 2'000'000U   ? 0U
                      : p.reference_hz < 4'000'000U ? 1U
                      : p.reference_hz < 8'000'000U ? 2U
                                                    : 3U;
  const std::uint64_t vco = static_cast<std::uint64_t>(p.reference_hz) * r.pll1_n;
  if (vco < 192'000'000U || vco > 960'000'000U) {
    p.error = ClockError::kVcoOutOfRange;
    return p;
  }
  p.vco_hz = static_cast<std::uint32_t>(vco);
  p.cpu_hz = p.vco_hz / r.pll1_p;
  if (p.cpu_hz > 480'000'000U) {
    p.error = ClockError::kCpuTooFast;
    return p;
  }
  p.ahb_hz = p.cpu_hz / 2U;
  p.apb_hz = p.ahb_hz / 2U;
  p.timer_hz = 2U * p.apb_hz;
  p.fdcan_kernel_hz = p.vco_hz / r.pll1_q;
  p.overdrive = p.cpu_hz > 400'000'000U;
  // RM0433 table 17 (VOS0/VOS1 columns), by the AXI clock.
  const std::uint32_t axi_mhz = p.ahb_hz / 1'000'000U;
  p.flash_latency = axi_mhz <= 70U ? 0U : axi_mhz <= 140U ? 1U : axi_mhz <= 210U ? 2U : axi_mhz <= 225U ? 3U : 4U;
  p.flash_wrhighfreq = axi_mhz <= 70U ? 0U : axi_mhz <= 185U ? 1U : 2U;

  p.pllckselr = rcc::kPllckselrPllsrc(rcc::kPllsrcHse) | rcc::kPllckselrDivm1(r.pll1_m);
  p.pllcfgr = rcc::kPllcfgrPll1Rge(p.pll_input_range) | rcc::kPllcfgrDivp1En | rcc::kPllcfgrDivq1En;
  p.pll1divr = rcc::kPll1divrDivn1(r.pll1_n - 1U) | rcc::kPll1divrDivp1(r.pll1_p - 1U) |
               rcc::kPll1divrDivq1(r.pll1_q - 1U) | rcc::kPll1divrDivr1(1U);
  return p;
}

struct ClockBlocks {
  RccRegisters& rcc;
  PwrRegisters& pwr;
  SyscfgPwrcrRegister& syscfg_pwrcr;
  FlashAcrRegister& flash;
};

// Programs a checked plan. Each wait on a ready flag polls at most `spin_limit` times (kTimeout
// then; the caller traps: flying on the wrong clock is not an option).
[[nodiscard]] ClockError apply_clock_plan(const ClockPlan& plan, bool hse_bypass, const ClockBlocks& blocks,
                                          std::uint32_t spin_limit);

}  // namespace windhover::boards::stm32h743
