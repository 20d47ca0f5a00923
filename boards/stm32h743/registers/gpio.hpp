// General-purpose I/O (GPIO), RM0433 section 11.4; GPIOA at 0x58020000, one port every 0x400
// up to GPIOK (RM0433 table 8).
#pragma once

#include <cstddef>

#include "boards/stm32h743/registers/reg.hpp"

namespace windhover::boards::stm32h743 {

struct GpioRegisters {
  Reg32 MODER;    // 0x00 2 bits per pin: 0b10 = alternate function
  Reg32 OTYPER;   // 0x04 1 bit per pin: 0 = push-pull
  Reg32 OSPEEDR;  // 0x08 2 bits per pin: 0b11 = very high speed
  Reg32 PUPDR;    // 0x0C 2 bits per pin: 0 = none, 0b01 = pull-up
  Reg32 IDR;      // 0x10
  Reg32 ODR;      // 0x14
  Reg32 BSRR;     // 0x18
  Reg32 LCKR;     // 0x1C
  Reg32 AFR[2];   // 0x20 AFRL (pins 0-7), 0x24 AFRH (pins 8-15): 4 bits per pin
};
static_assert(offsetof(GpioRegisters, AFR) == 0x20);

[[nodiscard]] constexpr std::uintptr_t gpio_address(unsigned port) { return 0x58020000U + 0x400U * port; }

}  // namespace windhover::boards::stm32h743
