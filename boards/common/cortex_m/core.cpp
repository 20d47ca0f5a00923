#include "boards/common/cortex_m/core_registers.hpp"

namespace windhover::boards::cortex_m {

bool start_cycle_counter() {
  reg32_at(kDemcrAddress) = reg32_at(kDemcrAddress) | kDemcrTrcEna;
  reg32_at(kDwtLarAddress) = kDwtLarUnlockKey;  // the M7's DWT ignores writes while locked
  DwtRegisters& dwt = at<DwtRegisters>(kDwtAddress);
  dwt.CYCCNT = 0U;
  dwt.CTRL = dwt.CTRL | kDwtCtrlCycCntEna;
  const std::uint32_t before = dwt.CYCCNT;
  for (int i = 0; i < 16; ++i) {
    asm volatile("nop");
  }
  return dwt.CYCCNT != before;
}

void enable_caches() {
  ScbRegisters& scb = at<ScbRegisters>(kScbAddress);
  dsb();
  isb();
  scb.ICIALLU = 0U;  // invalidate the instruction cache
  dsb();
  isb();
  scb.CCR = scb.CCR | kScbCcrIcBit;
  dsb();
  isb();

  // Invalidate the data cache by set and way (CCSIDR of the level-1 data cache), then enable it.
  reg32_at(kCsselrAddress) = 0U;  // level 1, data cache
  dsb();
  const std::uint32_t ccsidr = reg32_at(kCcsidrAddress);
  const std::uint32_t sets = ((ccsidr >> 13) & 0x7FFFU) + 1U;  // NumSets bits 27:13
  const std::uint32_t ways = ((ccsidr >> 3) & 0x3FFU) + 1U;    // Associativity bits 12:3
  for (std::uint32_t set = 0; set < sets; ++set) {
    for (std::uint32_t way = 0; way < ways; ++way) {
      // Cortex-M7: 32-byte lines (set at bit 5), 4 ways (way at bits 31:30).
      scb.DCISW = (way << 30) | (set << 5);
    }
  }
  dsb();
  scb.CCR = scb.CCR | kScbCcrDcBit;
  dsb();
  isb();
}

void nvic_enable(unsigned irq, std::uint8_t priority) {
  NvicRegisters& nvic = at<NvicRegisters>(kNvicAddress);
  nvic.IPR[irq] = priority;
  nvic.ISER[irq / 32U] = 1U << (irq % 32U);
}

}  // namespace windhover::boards::cortex_m
