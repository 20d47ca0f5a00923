// Alternate-function pins (RM0433 11.3.2 "I/O pin alternate function multiplexer"). The pins a
// board may use for a peripheral signal are listed with their AF number from the STM32H743
// datasheet (DS12110 rev. 8, table 9 "Port A..K alternate functions"); a Pin that is not in the
// list does not compile (pin_supports() in a static_assert of the board description).
#pragma once

#include <array>
#include <cstdint>

#include "boards/stm32h743/registers/gpio.hpp"

namespace windhover::boards::stm32h743 {

enum class Port : std::uint8_t { kA = 0, kB, kC, kD, kE, kF, kG, kH, kI, kJ, kK };

struct Pin {
  Port port;
  std::uint8_t number;  // 0..15
  friend constexpr bool operator==(const Pin&, const Pin&) = default;
};

enum class Signal : std::uint8_t { kFdcan1Rx, kFdcan1Tx, kFdcan2Rx, kFdcan2Tx, kTim1Ch1, kTim1Ch2, kTim1Ch3, kTim1Ch4 };

struct PinFunction {
  Pin pin;
  Signal signal;
  std::uint8_t af;
};

inline constexpr std::array<PinFunction, 18> kPinFunctions{{
    {{Port::kA, 11}, Signal::kFdcan1Rx, 9},
    {{Port::kA, 12}, Signal::kFdcan1Tx, 9},
    {{Port::kB, 8}, Signal::kFdcan1Rx, 9},
    {{Port::kB, 9}, Signal::kFdcan1Tx, 9},
    {{Port::kD, 0}, Signal::kFdcan1Rx, 9},
    {{Port::kD, 1}, Signal::kFdcan1Tx, 9},
    {{Port::kB, 5}, Signal::kFdcan2Rx, 9},
    {{Port::kB, 6}, Signal::kFdcan2Tx, 9},
    {{Port::kB, 12}, Signal::kFdcan2Rx, 9},
    {{Port::kB, 13}, Signal::kFdcan2Tx, 9},
    {{Port::kA, 8}, Signal::kTim1Ch1, 1},
    {{Port::kA, 9}, Signal::kTim1Ch2, 1},
    {{Port::kA, 10}, Signal::kTim1Ch3, 1},
    {{Port::kA, 11}, Signal::kTim1Ch4, 1},
    {{Port::kE, 9}, Signal::kTim1Ch1, 1},
    {{Port::kE, 11}, Signal::kTim1Ch2, 1},
    {{Port::kE, 13}, Signal::kTim1Ch3, 1},
    {{Port::kE, 14}, Signal::kTim1Ch4, 1},
}};

[[nodiscard]] constexpr bool pin_supports(Pin pin, Signal signal) {
  for (const PinFunction& f : kPinFunctions) {
    if (f.pin == pin && f.signal == signal) {
      return true;
    }
  }
  return false;
}

[[nodiscard]] constexpr std::uint8_t alternate_function(Pin pin, Signal signal) {
  for (const PinFunction& f : kPinFunctions) {
    if (f.pin == pin && f.signal == signal) {
      return f.af;
    }
  }
  return 0xFFU;
}

// Alternate function `af`, push-pull, very high speed, optional pull-up.
inline void configure_alternate(GpioRegisters& gpio, std::uint8_t number, std::uint8_t af, bool pull_up) {
  const unsigned two = 2U * number;
  modify(gpio.OSPEEDR, 0b11U << two, 0b11U << two);
  modify(gpio.OTYPER, 1U << number, 0U);
  modify(gpio.PUPDR, 0b11U << two, (pull_up ? 0b01U : 0U) << two);
  const unsigned four = 4U * (number % 8U);
  modify(gpio.AFR[number / 8U], 0xFU << four, static_cast<std::uint32_t>(af) << four);
  modify(gpio.MODER, 0b11U << two, 0b10U << two);  // last: the pin switches with its AF set
}

}  // namespace windhover::boards::stm32h743
