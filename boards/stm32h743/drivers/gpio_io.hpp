// Plain GPIO output and input (RM0433 11.4: MODER 0b01 output, 0b00 input; BSRR sets the pin with
// bits 0..15 and resets it with bits 16..31 in one store, so no read-modify-write of ODR races an
// interrupt that drives another pin of the port). For the pins that are no peripheral's
// alternate function: a chip select, a data-ready input. gpio_pin.hpp has the alternate
// functions.
#pragma once

#include <cstdint>

#include "boards/stm32h743/registers/gpio.hpp"

namespace windhover::boards::stm32h743 {

enum class GpioPull : std::uint8_t { kNone = 0b00, kUp = 0b01, kDown = 0b10 };

inline void write_pin(GpioRegisters& gpio, std::uint8_t number, bool high) {
  gpio.BSRR = high ? bit(number) : bit(16U + number);
}

[[nodiscard]] inline bool read_pin(const GpioRegisters& gpio, std::uint8_t number) {
  return (gpio.IDR & bit(number)) != 0U;
}

// Push-pull output at `initial_high`, high speed (0b10: edges of a few ns, enough for a chip
// select), no pull. The level is set before the mode so the pin never shows the other one.
inline void configure_output(GpioRegisters& gpio, std::uint8_t number, bool initial_high) {
  const unsigned two = 2U * number;
  write_pin(gpio, number, initial_high);
  modify(gpio.OTYPER, 1U << number, 0U);
  modify(gpio.OSPEEDR, 0b11U << two, 0b10U << two);
  modify(gpio.PUPDR, 0b11U << two, 0U);
  modify(gpio.MODER, 0b11U << two, 0b01U << two);
}

inline void configure_input(GpioRegisters& gpio, std::uint8_t number, GpioPull pull) {
  const unsigned two = 2U * number;
  modify(gpio.PUPDR, 0b11U << two, static_cast<std::uint32_t>(pull) << two);
  modify(gpio.MODER, 0b11U << two, 0U);
}

}  // namespace windhover::boards::stm32h743
