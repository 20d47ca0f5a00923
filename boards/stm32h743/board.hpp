// Board description of stm32h743: a Pixhawk-class flight controller on an STM32H743 (Cortex-M7
// with FPv5-D16, revision V silicon for 480 MHz), 8 MHz HSE crystal, DroneCAN on FDCAN1 at
// 1 Mbit/s, four ESC outputs on TIM1 (PWM or DShot600) when the ESCs are not on DroneCAN.
// Declarative: the drivers and main.cpp read only these constants, and each one is checked at
// compile time below (a pin without the signal, a clock out of range or a bit rate the kernel
// clock cannot make does not build).
// Pins as on Pixhawk FMUv5/FMUv6 (CAN1 on PD0/PD1, FMU PWM 1-4 on PE14/PE13/PE11/PE9).
#pragma once

#include <cstdint>

#include "boards/stm32h743/drivers/clock_tree.hpp"
#include "boards/stm32h743/drivers/dshot_output.hpp"
#include "boards/stm32h743/drivers/fdcan_config.hpp"
#include "boards/stm32h743/drivers/gpio_pin.hpp"
#include "boards/stm32h743/drivers/pwm_output.hpp"
#include "boards/stm32h743/drivers/spi_pins.hpp"
#include "boards/stm32h743/drivers/spi_port.hpp"

namespace windhover::boards::stm32h743 {

enum class EscProtocol : std::uint8_t { kDroneCan, kPwm, kDshot600 };

// What the flight loop flies on (flight_board.hpp).
//   kEstimate      the on-board estimator (firmware/estimation): the IMU on SPI, barometer,
//                  magnetometer and GNSS from a DroneCAN GNSS/compass/baro module. A real airframe.
//   kVehicleState  windhover.sil.VehicleState from the SIL plant over CAN: hardware in the loop
//                  against windhover-plant (the board's own IMU would sit still on the bench).
enum class StateSource : std::uint8_t { kEstimate, kVehicleState };

struct Board {
  static constexpr const char* kName = "stm32h743";

  // Clock: HSE 8 MHz / M 2 = 4 MHz reference, x N 240 = 960 MHz VCO, / P 2 = 480 MHz CPU,
  // / Q 12 = 80 MHz FDCAN kernel clock; AHB 240 MHz, APB 120 MHz, timers 240 MHz.
  static constexpr ClockRequest kClock{8'000'000U, 2U, 240U, 2U, 12U, false};
  static constexpr ClockPlan kClockPlan = plan_clock(kClock);
  static_assert(kClockPlan.ok(), "clock request outside the STM32H743's limits");
  static_assert(kClockPlan.cpu_hz == 480'000'000U && kClockPlan.fdcan_kernel_hz == 80'000'000U);

  // The fixed-rate loop and its tick.
  static constexpr float kLoopRateHz = 1000.0F;
  static constexpr std::uint32_t kTickHz = 1000U;

  // DroneCAN on FDCAN1, classic CAN 1 Mbit/s, sample point 87.5 %.
  static constexpr std::uint32_t kCanBitrate = 1'000'000U;
  static constexpr auto kCanTiming = nominal_bit_timing(kClockPlan.fdcan_kernel_hz, kCanBitrate, 875U);
  static_assert(kCanTiming.has_value(), "the FDCAN kernel clock cannot make this bit rate");
  static constexpr Pin kCanRx{Port::kD, 0};
  static constexpr Pin kCanTx{Port::kD, 1};
  static_assert(pin_supports(kCanRx, Signal::kFdcan1Rx) && pin_supports(kCanTx, Signal::kFdcan1Tx));
  // FDCAN1 owns the first part of the message RAM: 8 extended filters, 32 Rx, 16 Tx elements.
  static constexpr MessageRamRequest kCanRam{0U, 0U, 8U, 32U, 16U};
  static_assert(layout_message_ram(kCanRam).ok);
  static constexpr std::uint8_t kNodeId = 10U;
  static constexpr std::uint8_t kEscNodeId = 20U;

  // State: the on-board estimate by default.
  static constexpr StateSource kStateSource = StateSource::kEstimate;
  static constexpr std::uint8_t kStateSourceNodeId = 20U;  // kVehicleState: the SIL plant's node
  // kEstimate: the node whose StaticPressure, StaticTemperature, MagneticFieldStrength2 and Fix2
  // are fused (a Here3-class GNSS/compass/baro module; the plant in SIL). Until dynamic node IDs
  // exist, the module is configured with this ID.
  static constexpr std::uint8_t kSensorNodeId = 20U;
  // Site settings of the estimator: magnetic declination (east positive) of where it flies, and
  // a GNSS receiver's delay (u-blox M8/M9: 110 ms, as EKF2_GPS_DELAY's default). The local frame's
  // origin is the first 3-D fix.
  static constexpr float kMagDeclinationDeg = 0.0F;
  static constexpr std::uint32_t kGnssDelayUs = 110'000U;

  // Pilot: RCInput from an AP_Periph-class DroneCAN RC receiver node with the default channel
  // mapping (firmware/app/rc_mapping.hpp, docs/pilot.md): its arm switch arms (throttle down, the
  // arming checks passing), its mode switch selects position hold or the mission; RC loss lands.
  static constexpr std::uint8_t kRcNodeId = 30U;

  // IMU: ICM-42688-P on SPI1, FMUv6X pin-out (spi_pins.hpp kImuSpi1Pins: SCK PA5, MISO PG9,
  // MOSI PB5, CS PI9, data-ready PF2 on EXTI line 2), 1 kHz ODR = the loop rate. SPI123's kernel
  // clock is pll1_q_ck (RCC_D2CCIP1R.SPI123SEL reset value), the FDCAN's too: 80 MHz / 4 = 20 MHz
  // SCK, under the chip's 24 MHz.
  static constexpr SpiDevicePins kImuPins = kImuSpi1Pins;
  static constexpr SpiConfig kImuSpi{kClockPlan.fdcan_kernel_hz, 24'000'000U};
  static_assert(spi_clock_choice(kImuSpi.kernel_clock_hz, kImuSpi.max_sck_hz).sck_hz == 20'000'000U);

  // ESCs: DroneCAN RawCommand by default; PWM or DShot600 on TIM1 channels 1-4 (the same pins)
  // as the alternatives.
  static constexpr EscProtocol kEscProtocol = EscProtocol::kDroneCan;
  static constexpr PwmConfig kPwm{kClockPlan.timer_hz, 400U, 1000U, 2000U, 1000U};
  static_assert(pwm_timing(kPwm).has_value());
  // DShot600: 1.667 us bits, 75 % / 37.5 % high, TIM1's update requests on DMA1 stream 0
  // (DMAMUX1 channel 0); nothing else on the board uses DMA.
  static constexpr DshotConfig kDshot{kClockPlan.timer_hz, 600'000U, 750U, 375U};
  static_assert(dshot_timing(kDshot).has_value(), "the TIM1 clock cannot make the DShot bit timing (dshot_timing)");
  static constexpr DshotDma kDshotDma{1U, 0U};
  static constexpr Pin kPwmPins[4] = {{Port::kE, 9}, {Port::kE, 11}, {Port::kE, 13}, {Port::kE, 14}};
  static_assert(pin_supports(kPwmPins[0], Signal::kTim1Ch1) && pin_supports(kPwmPins[1], Signal::kTim1Ch2) &&
                pin_supports(kPwmPins[2], Signal::kTim1Ch3) && pin_supports(kPwmPins[3], Signal::kTim1Ch4));

  // Airframe and gains compiled in (firmware/app/settings.hpp, generated from sil/config).
  static constexpr const char* kAirframe = "iris";
  static constexpr const char* kGains = "iris";
};

}  // namespace windhover::boards::stm32h743
