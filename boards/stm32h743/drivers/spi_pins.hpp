// SPI1 pins and their alternate function (AF5 for all of them: DS12110 table 9 "Port A..K
// alternate functions", checked against NuttX's stm32h7x3xx_pinmap.h GPIO_SPI1_SCK_1..3,
// GPIO_SPI1_MISO_1..3, GPIO_SPI1_MOSI_1..3). A separate table from gpio_pin.hpp's kPinFunctions
// (shared, not edited): pin_supports() / alternate_function() here are overloads on SpiSignal, so
// a board writes static_assert(pin_supports(pin, SpiSignal::kSpi1Sck)) the same way.
//
// The IMU bus, as on the Pixhawk FMUv6X (PX4-Autopilot boards/px4/fmu-v6x: nuttx-config/include/
// board.h GPIO_SPI1_SCK = PA5, GPIO_SPI1_MISO = PG9, GPIO_SPI1_MOSI = PB5; src/spi.cpp SPI1 device
// CS = PI9, DRDY = PF2). None of them is used by this board for anything else (CAN PD0/PD1, PWM
// PE9/11/13/14). PF2 is EXTI line 2 (SYSCFG_EXTICR1 bits 11:8 = port F).
#pragma once

#include <array>
#include <cstdint>

#include "boards/stm32h743/drivers/gpio_pin.hpp"

namespace windhover::boards::stm32h743 {

enum class SpiSignal : std::uint8_t { kSpi1Sck, kSpi1Miso, kSpi1Mosi };

struct SpiPinFunction {
  Pin pin;
  SpiSignal signal;
  std::uint8_t af;
};

inline constexpr std::array<SpiPinFunction, 9> kSpiPinFunctions{{
    {{Port::kA, 5}, SpiSignal::kSpi1Sck, 5},
    {{Port::kB, 3}, SpiSignal::kSpi1Sck, 5},
    {{Port::kG, 11}, SpiSignal::kSpi1Sck, 5},
    {{Port::kA, 6}, SpiSignal::kSpi1Miso, 5},
    {{Port::kB, 4}, SpiSignal::kSpi1Miso, 5},
    {{Port::kG, 9}, SpiSignal::kSpi1Miso, 5},
    {{Port::kA, 7}, SpiSignal::kSpi1Mosi, 5},
    {{Port::kB, 5}, SpiSignal::kSpi1Mosi, 5},
    {{Port::kD, 7}, SpiSignal::kSpi1Mosi, 5},
}};

[[nodiscard]] constexpr bool pin_supports(Pin pin, SpiSignal signal) {
  for (const SpiPinFunction& f : kSpiPinFunctions) {
    if (f.pin == pin && f.signal == signal) {
      return true;
    }
  }
  return false;
}

[[nodiscard]] constexpr std::uint8_t alternate_function(Pin pin, SpiSignal signal) {
  for (const SpiPinFunction& f : kSpiPinFunctions) {
    if (f.pin == pin && f.signal == signal) {
      return f.af;
    }
  }
  return 0xFFU;
}

struct SpiDevicePins {
  Pin sck;
  Pin miso;
  Pin mosi;
  Pin chip_select;  // GPIO output driven by SpiPort
  Pin data_ready;   // GPIO input on an EXTI line (DataReadyLine)
};

// The ICM-42688-P on SPI1, FMUv6X pin-out (see the header comment).
inline constexpr SpiDevicePins kImuSpi1Pins{{Port::kA, 5}, {Port::kG, 9}, {Port::kB, 5}, {Port::kI, 9}, {Port::kF, 2}};
static_assert(pin_supports(kImuSpi1Pins.sck, SpiSignal::kSpi1Sck));
static_assert(pin_supports(kImuSpi1Pins.miso, SpiSignal::kSpi1Miso));
static_assert(pin_supports(kImuSpi1Pins.mosi, SpiSignal::kSpi1Mosi));

// SCK, MISO, MOSI of SPI1 to their alternate function. SCK with a pull-up: mode 3 idles high, and
// the pin holds that level even before the SPI drives it (CFG2.AFCNTR keeps it driven after).
// MISO with a pull-up too, so a missing chip reads 0xFF rather than noise.
inline void configure_spi1_pins(GpioRegisters& sck_port, GpioRegisters& miso_port, GpioRegisters& mosi_port,
                                const SpiDevicePins& pins) {
  configure_alternate(sck_port, pins.sck.number, alternate_function(pins.sck, SpiSignal::kSpi1Sck), true);
  configure_alternate(miso_port, pins.miso.number, alternate_function(pins.miso, SpiSignal::kSpi1Miso), true);
  configure_alternate(mosi_port, pins.mosi.number, alternate_function(pins.mosi, SpiSignal::kSpi1Mosi), false);
}

}  // namespace windhover::boards::stm32h743
