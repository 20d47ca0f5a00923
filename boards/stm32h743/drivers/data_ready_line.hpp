// A data-ready input on an EXTI line (RM0433 chapter "Extended interrupt and event controller
// (EXTI)"; registers/exti.hpp): GPIO port P pin n drives EXTI line n (SYSCFG_EXTICR routing),
// rising edge, pending bit in EXTI_CPUPR1.
//
// Polled, no interrupt handler: the board calls take_pending() once per loop period and, when it
// is true, the IMU's on_data_ready() from the loop. Nothing is then shared between an interrupt
// and the loop (Icm42688's ring is not lock-free against an on_data_ready() from a handler), the
// SPI bus is only used from one context, and the loop's timing does not depend on when the chip
// fires. The cost is latency: a FIFO read up to one loop period after the edge, which the FIFO
// absorbs (the driver timestamps from the read time and the ODR).
// The edge is latched by the EXTI: the ICM-42688-P's 8 us pulse between two polls is not missed.
// Several pulses between two polls read as one; the FIFO count says how many records there are.
//
// CPUIMR1 is set for the line: on the H7's EXTI the CPU interrupt mask gates the configurable
// event on its way to the CPU pending register (RM0433 EXTI "functional description", the
// configurable event path), so a masked line might never show as pending. The NVIC interrupt of
// the line (EXTI2_IRQn for PF2) is left disabled, so no handler runs; its NVIC pending bit may be
// set and stays harmless while disabled (clear it in the NVIC before ever enabling it).
#pragma once

#include <cstdint>

#include "boards/stm32h743/drivers/gpio_pin.hpp"
#include "boards/stm32h743/registers/exti.hpp"

namespace windhover::boards::stm32h743 {

class DataReadyLine {
 public:
  DataReadyLine(ExtiRegisters& exti, SyscfgRegisters& syscfg, Pin pin) : exti_(&exti), syscfg_(&syscfg), pin_(pin) {}

  // SYSCFG_EXTICR: line n from port P; rising edge only; CPU interrupt unmasked at the EXTI (see
  // above); any pending edge from before cleared. The SYSCFG clock (RCC APB4ENR.SYSCFGEN) and the
  // pin as an input (gpio_io.hpp configure_input) are the board's. False for a pin above 15.
  [[nodiscard]] bool configure();

  // Whether an edge came since the last call; clears it (write 1 to CPUPR1: a write of 0 to the
  // other bits leaves them alone).
  [[nodiscard]] bool take_pending();

  [[nodiscard]] unsigned line() const { return pin_.number; }

 private:
  ExtiRegisters* exti_;
  SyscfgRegisters* syscfg_;
  Pin pin_;
};

}  // namespace windhover::boards::stm32h743
