// Clock tree plan and its programming sequence, on RCC/PWR/SYSCFG/FLASH blocks in RAM.
#include <gtest/gtest.h>

#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/drivers/clock_tree.hpp"

namespace windhover::boards::stm32h743 {
namespace {

TEST(Stm32ClockTree, BoardRequestGives480MHzCpuAnd80MHzFdcanKernelClock) {
  constexpr ClockPlan p = Board::kClockPlan;
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.reference_hz, 4'000'000U);
  EXPECT_EQ(p.vco_hz, 960'000'000U);
  EXPECT_EQ(p.cpu_hz, 480'000'000U);
  EXPECT_EQ(p.ahb_hz, 240'000'000U);
  EXPECT_EQ(p.apb_hz, 120'000'000U);
  EXPECT_EQ(p.timer_hz, 240'000'000U);
  EXPECT_EQ(p.fdcan_kernel_hz, 80'000'000U);
  EXPECT_TRUE(p.overdrive);
  EXPECT_EQ(p.flash_latency, 4U);  // RM0433 table 17: 240 MHz AXI at VOS0
  EXPECT_EQ(p.flash_wrhighfreq, 2U);
  EXPECT_EQ(p.pll_input_range, 2U);  // 4-8 MHz
  EXPECT_EQ(rcc::kPll1divrDivn1.get(p.pll1divr), 239U);
  EXPECT_EQ(rcc::kPll1divrDivp1.get(p.pll1divr), 1U);
  EXPECT_EQ(rcc::kPll1divrDivq1.get(p.pll1divr), 11U);
  EXPECT_EQ(rcc::kPllckselrDivm1.get(p.pllckselr), 2U);
  EXPECT_EQ(rcc::kPllckselrPllsrc.get(p.pllckselr), rcc::kPllsrcHse);
  EXPECT_NE(p.pllcfgr & rcc::kPllcfgrDivq1En, 0U);
  EXPECT_EQ(p.pllcfgr & rcc::kPllcfgrPll1Vcosel, 0U);  // wide VCO
}

struct BadRequest {
  ClockRequest request;
  ClockError error;
};

TEST(Stm32ClockTree, RequestsOutsideTheLimitsAreRefused) {
  const BadRequest cases[] = {
      {{3'000'000U, 1U, 240U, 2U, 12U, false}, ClockError::kHseOutOfRange},
      {{8'000'000U, 2U, 240U, 3U, 12U, false}, ClockError::kDividerOutOfRange},  // odd DIVP1
      {{8'000'000U, 0U, 240U, 2U, 12U, false}, ClockError::kDividerOutOfRange},
      {{8'000'000U, 16U, 240U, 2U, 12U, false}, ClockError::kReferenceOutOfRange},  // 0.5 MHz
      {{8'000'000U, 2U, 300U, 2U, 12U, false}, ClockError::kVcoOutOfRange},         // 1200 MHz
      {{8'000'000U, 2U, 40U, 2U, 12U, false}, ClockError::kVcoOutOfRange},          // 160 MHz
  };
  for (const BadRequest& c : cases) {
    EXPECT_EQ(plan_clock(c.request).error, c.error) << c.request.pll1_m << " " << c.request.pll1_n;
  }
}

TEST(Stm32ClockTree, FlashWaitStatesFollowTheAxiClock) {
  struct Case {
    std::uint32_t n;
    std::uint32_t p;
    std::uint32_t latency;
    std::uint32_t wrhighfreq;
  };
  // 4 MHz reference: cpu = 4 MHz * n / p, AXI = cpu / 2.
  const Case cases[] = {{70U, 2U, 0U, 0U},    // AXI 70 MHz
                        {140U, 2U, 1U, 1U},   // 140
                        {200U, 2U, 2U, 2U},   // 200
                        {220U, 2U, 3U, 2U},   // 220
                        {240U, 2U, 4U, 2U}};  // 240
  for (const Case& c : cases) {
    const ClockPlan p = plan_clock({8'000'000U, 2U, c.n, c.p, 12U, false});
    ASSERT_TRUE(p.ok()) << c.n;
    EXPECT_EQ(p.flash_latency, c.latency) << c.n;
    EXPECT_EQ(p.flash_wrhighfreq, c.wrhighfreq) << c.n;
    EXPECT_EQ(p.overdrive, p.cpu_hz > 400'000'000U);
  }
}

struct FakeClockBlocks {
  RccRegisters rcc{};
  PwrRegisters pwr{};
  SyscfgPwrcrRegister syscfg{};
  FlashAcrRegister flash{};
  ClockBlocks blocks() { return ClockBlocks{rcc, pwr, syscfg, flash}; }
  // What the hardware would report once each step has completed.
  void ready() {
    pwr.CSR1 = pwr::kCsr1ActVosRdy;
    pwr.D3CR = pwr::kD3crVosRdy;
    rcc.CR = rcc::kCrHseRdy | rcc::kCrPll1Rdy;
    rcc.CFGR = rcc::kCfgrSws(rcc::kSwPll1);
  }
};

TEST(Stm32ClockTree, ApplyProgramsEveryRegisterOfThePlan) {
  FakeClockBlocks fake;
  fake.ready();
  ASSERT_EQ(apply_clock_plan(Board::kClockPlan, false, fake.blocks(), 100U), ClockError::kNone);
  EXPECT_EQ(fake.pwr.CR3 & (pwr::kCr3LdoEn | pwr::kCr3Bypass | pwr::kCr3ScuEn), pwr::kCr3LdoEn);
  EXPECT_EQ(pwr::kD3crVos.get(fake.pwr.D3CR), pwr::kVosScale1);
  EXPECT_NE(fake.syscfg.PWRCR & kSyscfgPwrcrOden, 0U);
  EXPECT_NE(fake.rcc.APB4ENR & rcc::kApb4enrSyscfgEn, 0U);
  EXPECT_NE(fake.rcc.CR & rcc::kCrHseOn, 0U);
  EXPECT_EQ(fake.rcc.CR & rcc::kCrHseByp, 0U);
  EXPECT_NE(fake.rcc.CR & rcc::kCrPll1On, 0U);
  EXPECT_EQ(fake.rcc.PLLCKSELR, Board::kClockPlan.pllckselr);
  EXPECT_EQ(fake.rcc.PLLCFGR, Board::kClockPlan.pllcfgr);
  EXPECT_EQ(fake.rcc.PLL1DIVR, Board::kClockPlan.pll1divr);
  EXPECT_EQ(flash::kAcrLatency.get(fake.flash.ACR), 4U);
  EXPECT_EQ(flash::kAcrWrHighFreq.get(fake.flash.ACR), 2U);
  EXPECT_EQ(rcc::kD1cfgrHpre.get(fake.rcc.D1CFGR), rcc::kHpreDiv2);
  EXPECT_EQ(rcc::kD1cfgrD1ppre.get(fake.rcc.D1CFGR), rcc::kPpreDiv2);
  EXPECT_EQ(rcc::kD1cfgrD1cpre.get(fake.rcc.D1CFGR), 0U);
  EXPECT_EQ(rcc::kD2cfgrD2ppre1.get(fake.rcc.D2CFGR), rcc::kPpreDiv2);
  EXPECT_EQ(rcc::kD2cfgrD2ppre2.get(fake.rcc.D2CFGR), rcc::kPpreDiv2);
  EXPECT_EQ(rcc::kD3cfgrD3ppre.get(fake.rcc.D3CFGR), rcc::kPpreDiv2);
  EXPECT_EQ(rcc::kCfgrSw.get(fake.rcc.CFGR), rcc::kSwPll1);
  EXPECT_EQ(rcc::kD2ccip1rFdcansel.get(fake.rcc.D2CCIP1R), rcc::kFdcanselPll1Q);
}

TEST(Stm32ClockTree, ApplyStopsWhenAReadyFlagNeverComes) {
  FakeClockBlocks fake;
  fake.ready();
  fake.rcc.CR = rcc::kCrPll1Rdy;  // the crystal never starts
  EXPECT_EQ(apply_clock_plan(Board::kClockPlan, false, fake.blocks(), 100U), ClockError::kTimeout);
  EXPECT_EQ(rcc::kCfgrSw.get(fake.rcc.CFGR), 0U);  // never switched to the PLL
  EXPECT_EQ(fake.rcc.CR & rcc::kCrPll1On, 0U);
}

}  // namespace
}  // namespace windhover::boards::stm32h743
