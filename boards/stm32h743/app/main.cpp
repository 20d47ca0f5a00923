// The stm32h743 flight image: clocks to 480 MHz, FDCAN1 at 1 Mbit/s with the DroneCAN filters,
// PWM if the board says so, the cycle clock and its 1 kHz tick, the ICM-42688-P on SPI1 and the
// on-board estimator when the board flies on its estimate (board.hpp kStateSource), then the
// flight loop (app::FlightLoop) on the compiled-in airframe and gains, for ever. Any failure
// before the loop traps (no flying on a half-configured board).
#include <array>
#include <cstdint>
#include <numbers>

#include "boards/common/cortex_m/core_registers.hpp"
#include "boards/common/cortex_m/runtime.hpp"
#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/drivers/gpio_io.hpp"
#include "boards/stm32h743/drivers/spi_pins.hpp"
#include "boards/stm32h743/drivers/unique_id.hpp"
#include "boards/stm32h743/flight_board.hpp"
#include "boards/stm32h743/registers/exti.hpp"
#include "boards/stm32h743/registers/gpio.hpp"
#include "boards/stm32h743/registers/spi.hpp"
#include "firmware/app/flight_loop.hpp"
#include "firmware/app/settings.hpp"
#include "firmware/estimation/eskf.hpp"
#include "windhover/build_revision.hpp"
#include "windhover/compiled_settings.hpp"

namespace {

namespace h7 = windhover::boards::stm32h743;
namespace cm = windhover::boards::cortex_m;
namespace app = windhover::app;
using h7::Board;

constexpr std::uint32_t kSpinLimit = 10'000'000U;  // polls of a ready flag (~0.1 s at 480 MHz)
constexpr std::uint32_t kTrapClock = 10U;
constexpr std::uint32_t kTrapCan = 11U;
constexpr std::uint32_t kTrapPwm = 12U;
constexpr std::uint32_t kTrapTick = 13U;
constexpr std::uint32_t kTrapConfig = 14U;
constexpr std::uint32_t kTrapImu = 15U;
constexpr std::uint32_t kTrapEstimator = 16U;

constexpr bool kEstimate = Board::kStateSource == h7::StateSource::kEstimate;

// DroneCAN acceptance: ESC telemetry, NodeStatus, services to this node, the RC receiver's RCInput,
// and what the state needs: the plant's VehicleState (hardware in the loop), or the GNSS/compass/baro module's
// messages (on the estimate; the IMU is on SPI, so RawIMU is not taken from the bus).
constexpr std::array<h7::ExtendedFilter, 3> kCommonFilters{
    h7::dronecan_message_filter(windhover::dronecan::EscStatus::kDataTypeId),
    h7::dronecan_message_filter(windhover::dronecan::NodeStatus::kDataTypeId),
    h7::dronecan_service_filter(Board::kNodeId)};
constexpr auto kCanFilters = [] {
  if constexpr (kEstimate) {
    return std::array<h7::ExtendedFilter, 8>{
        kCommonFilters[0],
        kCommonFilters[1],
        kCommonFilters[2],
        h7::dronecan_message_filter(windhover::dronecan::RcInput::kDataTypeId),
        h7::dronecan_message_filter(windhover::dronecan::StaticPressure::kDataTypeId),
        h7::dronecan_message_filter(windhover::dronecan::StaticTemperature::kDataTypeId),
        h7::dronecan_message_filter(windhover::dronecan::MagneticFieldStrength2::kDataTypeId),
        h7::dronecan_message_filter(windhover::dronecan::GnssFix2::kDataTypeId)};
  } else {
    return std::array<h7::ExtendedFilter, 5>{
        h7::dronecan_message_filter(windhover::dronecan::VehicleState::kDataTypeId), kCommonFilters[0],
        kCommonFilters[1], kCommonFilters[2], h7::dronecan_message_filter(windhover::dronecan::RcInput::kDataTypeId)};
  }
}();
static_assert(kCanFilters.size() <= Board::kCanRam.extended_filters);

template <std::size_t N>
const app::SettingSet* find_set(const std::array<app::SettingSet, N>& sets, const char* name) {
  for (const app::SettingSet& s : sets) {
    const char* a = s.name;
    const char* b = name;
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    if (*a == *b) {
      return &s;
    }
  }
  return nullptr;
}

// Static storage: counted as RAM in the size report, not as stack.
h7::FdcanPort g_can(cm::at<h7::FdcanRegisters>(h7::kFdcan1Address),
                    reinterpret_cast<volatile std::uint32_t*>(h7::kFdcanMessageRamAddress));
h7::TimerPwmOutput g_pwm(cm::at<h7::AdvancedTimerRegisters>(h7::kTim1Address));
// Runs in the static initialisation of g_node, before main(): the UID is in system memory and
// needs no clock, so it reads the same then as later.
app::FcNodeConfig node_config() {
  app::FcNodeConfig c;
  c.identity.node_id = Board::kNodeId;
  c.identity.name = "org.windhover.fc.stm32h743";
  c.identity.unique_id = h7::read_node_unique_id(cm::at<h7::UniqueIdRegisters>(h7::kUniqueIdAddress));
  c.identity.vcs_commit = windhover::build::kVcsCommit;
  c.state_source_node_id = Board::kStateSourceNodeId;
  c.esc_node_id = Board::kEscNodeId;
  c.esc_rate_hz = Board::kLoopRateHz;
  c.sensor_node_id = Board::kSensorNodeId;
  c.gnss_delay_us = Board::kGnssDelayUs;
  c.rc_node_id = Board::kRcNodeId;
  return c;
}
h7::FlightNode g_node(g_can, node_config());

// The IMU and the estimator: used when the board flies on its estimate (constructed either way).
h7::SpiPort g_imu_spi{h7::SpiMmio{cm::at<h7::SpiRegisters>(h7::kSpi1Address),
                                  cm::at<h7::GpioRegisters>(h7::gpio_address(static_cast<unsigned>(
                                      Board::kImuPins.chip_select.port))),
                                  Board::kImuPins.chip_select.number}};
h7::CycleDelay g_delay{{}, Board::kClockPlan.cpu_hz};
h7::Imu g_imu(g_imu_spi, g_delay);
h7::DataReadyLine g_imu_ready(cm::at<h7::ExtiRegisters>(h7::kExtiAddress), cm::at<h7::SyscfgRegisters>(h7::kSyscfgAddress),
                              Board::kImuPins.data_ready);
windhover::estimation::Eskf g_filter;
h7::BoardEstimator g_estimator(g_filter, g_imu, g_node.sensors().baro, g_node.sensors().mag, g_node.sensors().gnss,
                               g_node.sensors().ext);

template <h7::StateSource kSource>
auto make_state_input() {
  if constexpr (kSource == h7::StateSource::kEstimate) {
    return h7::EstimatorStateInput{&g_node, &g_imu, &g_imu_ready, &g_estimator};
  } else {
    return h7::NodeStateInput{&g_node};
  }
}
// The ESC output the board description chose (a template, so the other branch is not compiled).
template <h7::EscProtocol kProtocol>
auto make_esc_output() {
  if constexpr (kProtocol == h7::EscProtocol::kPwm) {
    return h7::PwmEscOutput{&g_pwm};
  } else {
    return h7::NodeEscOutput{&g_node};
  }
}
h7::FlightBoard g_board{h7::CycleClock{},
                        make_state_input<Board::kStateSource>(),
                        make_esc_output<Board::kEscProtocol>(),
                        h7::NoArmingInput{},
                        h7::DroppingTelemetry{},
                        &g_can,
                        &g_node,
                        h7::NodePilotInput{&g_node}};
// Its mission source is PointHold (setpoint_source.hpp): the image carries no scripted mission;
// the mode switch's high position holds where the vehicle is (docs/pilot.md).
app::FlightLoop<h7::FlightBoard, app::PointHold> g_loop(g_board);

void start_pins_and_peripherals() {
  h7::RccRegisters& rcc = cm::at<h7::RccRegisters>(h7::kRccAddress);
  rcc.AHB4ENR = rcc.AHB4ENR | h7::rcc::ahb4enr_gpio_en(static_cast<unsigned>(Board::kCanRx.port)) |
                h7::rcc::ahb4enr_gpio_en(static_cast<unsigned>(Board::kPwmPins[0].port));
  rcc.APB1HENR = rcc.APB1HENR | h7::rcc::kApb1henrFdcanEn;
  rcc.APB2ENR = rcc.APB2ENR | h7::rcc::kApb2enrTim1En;
  cm::dsb();
  for (const h7::Pin pin : {Board::kCanRx, Board::kCanTx}) {
    const h7::Signal signal = pin == Board::kCanRx ? h7::Signal::kFdcan1Rx : h7::Signal::kFdcan1Tx;
    h7::configure_alternate(cm::at<h7::GpioRegisters>(h7::gpio_address(static_cast<unsigned>(pin.port))), pin.number,
                            h7::alternate_function(pin, signal), pin == Board::kCanRx);
  }
  if constexpr (Board::kEscProtocol == h7::EscProtocol::kPwm) {
    constexpr std::array<h7::Signal, 4> kChannels{h7::Signal::kTim1Ch1, h7::Signal::kTim1Ch2, h7::Signal::kTim1Ch3,
                                                  h7::Signal::kTim1Ch4};
    for (std::size_t i = 0; i < 4; ++i) {
      const h7::Pin pin = Board::kPwmPins[i];
      h7::configure_alternate(cm::at<h7::GpioRegisters>(h7::gpio_address(static_cast<unsigned>(pin.port))),
                              pin.number, h7::alternate_function(pin, kChannels[i]), false);
    }
  }
}

[[nodiscard]] h7::GpioRegisters& gpio_of(h7::Pin pin) {
  return cm::at<h7::GpioRegisters>(h7::gpio_address(static_cast<unsigned>(pin.port)));
}

// SPI1 and its pins, the data-ready line, the chip's start-up (icm42688.hpp: WHO_AM_I, reset,
// configuration read back, low-noise mode), the estimator's site settings. False on any failure.
bool start_imu_and_estimator(const windhover::control::VehicleParams<float>& airframe) {
  constexpr h7::SpiDevicePins pins = Board::kImuPins;
  h7::RccRegisters& rcc = cm::at<h7::RccRegisters>(h7::kRccAddress);
  rcc.AHB4ENR = rcc.AHB4ENR | h7::rcc::ahb4enr_gpio_en(static_cast<unsigned>(pins.sck.port)) |
                h7::rcc::ahb4enr_gpio_en(static_cast<unsigned>(pins.miso.port)) |
                h7::rcc::ahb4enr_gpio_en(static_cast<unsigned>(pins.mosi.port)) |
                h7::rcc::ahb4enr_gpio_en(static_cast<unsigned>(pins.chip_select.port)) |
                h7::rcc::ahb4enr_gpio_en(static_cast<unsigned>(pins.data_ready.port));
  rcc.APB2ENR = rcc.APB2ENR | h7::spi::kRccApb2enrSpi1En;
  rcc.APB4ENR = rcc.APB4ENR | h7::rcc::kApb4enrSyscfgEn;
  cm::dsb();
  h7::configure_spi1_pins(gpio_of(pins.sck), gpio_of(pins.miso), gpio_of(pins.mosi), pins);
  h7::configure_input(gpio_of(pins.data_ready), pins.data_ready.number, h7::GpioPull::kDown);
  if (g_imu_spi.start(Board::kImuSpi, kSpinLimit) != h7::SpiStartError::kNone || !g_imu_ready.configure()) {
    return false;
  }
  if (!g_imu.start(h7::Icm42688Config{}).ok()) {
    return false;
  }
  windhover::estimation::EskfConfig ec;
  ec.gravity_m_s2 = airframe.gravity_m_s2;
  ec.mag_declination_rad = Board::kMagDeclinationDeg * std::numbers::pi_v<float> / 180.0F;
  return g_filter.configure(ec).ok();
}

}  // namespace

int main() {
  cm::enable_caches();
  const h7::ClockBlocks blocks{cm::at<h7::RccRegisters>(h7::kRccAddress), cm::at<h7::PwrRegisters>(h7::kPwrAddress),
                               cm::at<h7::SyscfgPwrcrRegister>(h7::kSyscfgPwrcrAddress),
                               cm::at<h7::FlashAcrRegister>(h7::kFlashAcrAddress)};
  if (h7::apply_clock_plan(Board::kClockPlan, Board::kClock.hse_bypass, blocks, kSpinLimit) != h7::ClockError::kNone) {
    cm::trap(kTrapClock);
  }
  start_pins_and_peripherals();
  if (!g_board.clock.start(Board::kClockPlan.cpu_hz, Board::kTickHz)) {
    cm::trap(kTrapTick);
  }

  h7::FdcanConfig can;
  can.timing = *Board::kCanTiming;
  can.ram = Board::kCanRam;
  can.filters = kCanFilters;
  if (g_can.start(can, kSpinLimit) != h7::FdcanStartError::kNone) {
    cm::trap(kTrapCan);
  }
  if constexpr (Board::kEscProtocol == h7::EscProtocol::kPwm) {
    if (!g_pwm.start(Board::kPwm)) {
      cm::trap(kTrapPwm);
    }
  }

  const app::SettingSet* airframe = find_set(app::compiled::kAirframeSets, Board::kAirframe);
  const app::SettingSet* gains = find_set(app::compiled::kGainsSets, Board::kGains);
  windhover::control::VehicleParams<float> nominal{};
  windhover::control::ControllerConfig config{};
  if (airframe == nullptr || gains == nullptr || !app::apply_airframe(airframe->settings, nominal).ok() ||
      !app::apply_gains(gains->settings, config).ok()) {
    cm::trap(kTrapConfig);
  }
  if constexpr (kEstimate) {
    if (!start_imu_and_estimator(nominal)) {
      cm::trap(g_imu.started() ? kTrapEstimator : kTrapImu);
    }
  }
  app::LoopConfig loop;
  loop.rate_hz = Board::kLoopRateHz;
  // On the estimate the frame's origin is the first fix, off by the receiver's error: the hold
  // point is where the vehicle arms (MissionFrame, setpoint_source.hpp).
  loop.mission_frame = kEstimate ? app::MissionFrame::kFromArming : app::MissionFrame::kAbsolute;
  loop.pilot.enabled = true;  // the RC receiver arms and selects the mode (flight_board.hpp)
  if (!g_loop.configure(nominal, config, loop).ok()) {
    cm::trap(kTrapConfig);
  }
  cm::enable_interrupts();
  static volatile bool stop = false;  // never set: the loop runs until power-off
  g_loop.run(stop);
  return 0;
}
