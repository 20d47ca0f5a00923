// Alternate-function pins: the board's pins carry their signals, and configure_alternate()
// sets mode, type, speed, pull and AF bits of exactly that pin.
#include <gtest/gtest.h>

#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/drivers/gpio_pin.hpp"

namespace windhover::boards::stm32h743 {
namespace {

TEST(Stm32Gpio, BoardPinsCarryTheirSignalsAndOthersDoNot) {
  EXPECT_EQ(alternate_function(Board::kCanRx, Signal::kFdcan1Rx), 9U);
  EXPECT_EQ(alternate_function(Board::kCanTx, Signal::kFdcan1Tx), 9U);
  EXPECT_EQ(alternate_function(Board::kPwmPins[3], Signal::kTim1Ch4), 1U);
  EXPECT_FALSE(pin_supports(Board::kCanRx, Signal::kTim1Ch1));
  EXPECT_FALSE(pin_supports(Pin{Port::kD, 2}, Signal::kFdcan1Rx));
  EXPECT_TRUE(pin_supports(Pin{Port::kA, 11}, Signal::kFdcan1Rx));  // PA11 has both functions
  EXPECT_TRUE(pin_supports(Pin{Port::kA, 11}, Signal::kTim1Ch4));
}

TEST(Stm32Gpio, ConfigureAlternateSetsOnlyThatPin) {
  GpioRegisters gpio{};
  gpio.MODER = 0xFFFFFFFFU;  // reset state of most ports: analog
  configure_alternate(gpio, 1, 9, false);
  EXPECT_EQ((gpio.MODER >> 2) & 0b11U, 0b10U);
  EXPECT_EQ(gpio.MODER | (0b11U << 2), 0xFFFFFFFFU);  // other pins untouched
  EXPECT_EQ((gpio.AFR[0] >> 4) & 0xFU, 9U);
  EXPECT_EQ((gpio.OSPEEDR >> 2) & 0b11U, 0b11U);
  EXPECT_EQ(gpio.PUPDR, 0U);
  configure_alternate(gpio, 14, 1, true);
  EXPECT_EQ((gpio.MODER >> 28) & 0b11U, 0b10U);
  EXPECT_EQ((gpio.AFR[1] >> 24) & 0xFU, 1U);
  EXPECT_EQ((gpio.PUPDR >> 28) & 0b11U, 0b01U);
  EXPECT_EQ(gpio.OTYPER, 0U);
}

}  // namespace
}  // namespace windhover::boards::stm32h743
