#include "boards/stm32h743/drivers/clock_tree.hpp"

namespace windhover::boards::stm32h743 {
namespace {

bool wait_set(const Reg32& reg, std::uint32_t mask, std::uint32_t spin_limit) {
  for (std::uint32_t i = 0; i < spin_limit; ++i) {
    if ((reg & mask) == mask) {
      return true;
    }
  }
  return false;
}

}  // namespace

ClockError apply_clock_plan(const ClockPlan& plan, bool hse_bypass, const ClockBlocks& b, std::uint32_t spin_limit) {
  if (!plan.ok()) {
    return plan.error;
  }
  // 1. Supply: LDO on, bypass off (RM0433 5.4.1, "power supply configurations"); the
  //    configuration is write-once after reset, then wait for the active VOS to be ready.
  modify(b.pwr.CR3, pwr::kCr3Bypass | pwr::kCr3LdoEn | pwr::kCr3ScuEn, pwr::kCr3LdoEn);
  if (!wait_set(b.pwr.CSR1, pwr::kCsr1ActVosRdy, spin_limit)) {
    return ClockError::kTimeout;
  }
  // 2. Voltage scale 1, then VOS0 through the overdrive bit when above 400 MHz (RM0433 5.4.1).
  modify(b.pwr.D3CR, pwr::kD3crVos.mask(), pwr::kD3crVos(pwr::kVosScale1));
  if (!wait_set(b.pwr.D3CR, pwr::kD3crVosRdy, spin_limit)) {
    return ClockError::kTimeout;
  }
  if (plan.overdrive) {
    b.rcc.APB4ENR = b.rcc.APB4ENR | rcc::kApb4enrSyscfgEn;  // SYSCFG_PWRCR needs its clock
    b.syscfg_pwrcr.PWRCR = b.syscfg_pwrcr.PWRCR | kSyscfgPwrcrOden;
    if (!wait_set(b.pwr.D3CR, pwr::kD3crVosRdy, spin_limit)) {
      return ClockError::kTimeout;
    }
  }
  // 3. HSE on.
  modify(b.rcc.CR, rcc::kCrHseByp, hse_bypass ? rcc::kCrHseByp : 0U);
  b.rcc.CR = b.rcc.CR | rcc::kCrHseOn;
  if (!wait_set(b.rcc.CR, rcc::kCrHseRdy, spin_limit)) {
    return ClockError::kTimeout;
  }
  // 4. PLL1 from HSE, then on.
  b.rcc.PLLCKSELR = (b.rcc.PLLCKSELR & ~(rcc::kPllckselrPllsrc.mask() | rcc::kPllckselrDivm1.mask())) | plan.pllckselr;
  modify(b.rcc.PLLCFGR,
         rcc::kPllcfgrPll1Fracen | rcc::kPllcfgrPll1Vcosel | rcc::kPllcfgrPll1Rge.mask() | rcc::kPllcfgrDivp1En |
             rcc::kPllcfgrDivq1En | rcc::kPllcfgrDivr1En,
         plan.pllcfgr);
  b.rcc.PLL1DIVR = plan.pll1divr;
  b.rcc.CR = b.rcc.CR | rcc::kCrPll1On;
  if (!wait_set(b.rcc.CR, rcc::kCrPll1Rdy, spin_limit)) {
    return ClockError::kTimeout;
  }
  // 5. Flash wait states for the new AXI clock, before the switch (RM0433 4.3.8).
  b.flash.ACR = flash::kAcrLatency(plan.flash_latency) | flash::kAcrWrHighFreq(plan.flash_wrhighfreq);
  // 6. Bus prescalers: CPU /1, AHB /2, every APB /2.
  modify(b.rcc.D1CFGR, rcc::kD1cfgrHpre.mask() | rcc::kD1cfgrD1ppre.mask() | rcc::kD1cfgrD1cpre.mask(),
         rcc::kD1cfgrHpre(rcc::kHpreDiv2) | rcc::kD1cfgrD1ppre(rcc::kPpreDiv2) | rcc::kD1cfgrD1cpre(0U));
  modify(b.rcc.D2CFGR, rcc::kD2cfgrD2ppre1.mask() | rcc::kD2cfgrD2ppre2.mask(),
         rcc::kD2cfgrD2ppre1(rcc::kPpreDiv2) | rcc::kD2cfgrD2ppre2(rcc::kPpreDiv2));
  modify(b.rcc.D3CFGR, rcc::kD3cfgrD3ppre.mask(), rcc::kD3cfgrD3ppre(rcc::kPpreDiv2));
  // 7. System clock switch to pll1_p_ck and wait for the status to follow.
  modify(b.rcc.CFGR, rcc::kCfgrSw.mask(), rcc::kCfgrSw(rcc::kSwPll1));
  bool switched = false;
  for (std::uint32_t i = 0; i < spin_limit && !switched; ++i) {
    switched = rcc::kCfgrSws.get(b.rcc.CFGR) == rcc::kSwPll1;
  }
  if (!switched) {
    return ClockError::kTimeout;
  }
  // 8. FDCAN kernel clock from pll1_q_ck.
  modify(b.rcc.D2CCIP1R, rcc::kD2ccip1rFdcansel.mask(), rcc::kD2ccip1rFdcansel(rcc::kFdcanselPll1Q));
  return ClockError::kNone;
}

}  // namespace windhover::boards::stm32h743
