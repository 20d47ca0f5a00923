// The stm32h743 flight image: clocks to 480 MHz, FDCAN1 at 1 Mbit/s with the DroneCAN filters,
// PWM or DShot600 if the board says so, the cycle clock and its 1 kHz tick, the ICM-42688-P on
// SPI1 and the on-board estimator when the board flies on its estimate (board.hpp kStateSource), then the
// flight loop (app::FlightLoop) on the compiled-in airframe and gains, or on the parameters stored
// in the flash sector pair (board_params.hpp, docs/parameters.md "Storage"), for ever. Any failure
// before the loop traps (no flying on a half-configured board); a stored set that is missing or
// refused is not a failure: the defaults fly and g_param_status says why.
#include <array>
#include <cstdint>
#include <optional>

#include "boards/common/cortex_m/core_registers.hpp"
#include "boards/common/cortex_m/runtime.hpp"
#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/board_params.hpp"
#include "boards/stm32h743/drivers/flash_param_storage.hpp"
#include "boards/stm32h743/drivers/gpio_io.hpp"
#include "boards/stm32h743/drivers/spi_pins.hpp"
#include "boards/stm32h743/drivers/unique_id.hpp"
#include "boards/stm32h743/flight_board.hpp"
#include "boards/stm32h743/registers/dma.hpp"
#include "boards/stm32h743/registers/exti.hpp"
#include "boards/stm32h743/registers/gpio.hpp"
#include "boards/stm32h743/registers/spi.hpp"
#include "firmware/app/flight_loop.hpp"
#include "firmware/app/param_record.hpp"
#include "firmware/app/params.hpp"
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
constexpr std::uint32_t kTrapDshot = 17U;

constexpr bool kEstimate = Board::kStateSource == h7::StateSource::kEstimate;
constexpr bool kTim1Esc =
    Board::kEscProtocol == h7::EscProtocol::kPwm || Board::kEscProtocol == h7::EscProtocol::kDshot600;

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
constexpr const app::SettingSet* find_set(const std::array<app::SettingSet, N>& sets, const char* name) {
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
// The board's airframe and gains, chosen at compile time: only their settings are linked (the
// other compiled-in sets are not referenced, so the linker drops them: 2.6 KiB per gains set),
// and a name board.hpp misspells is a compile error rather than a trap at start-up.
static_assert(find_set(app::compiled::kAirframeSets, Board::kAirframe) != nullptr,
              "Board::kAirframe names no compiled-in airframe (app::compiled::kAirframeSets)");
static_assert(find_set(app::compiled::kGainsSets, Board::kGains) != nullptr,
              "Board::kGains names no compiled-in gains set (app::compiled::kGainsSets)");
constexpr std::span<const app::Setting> kAirframeSettings =
    find_set(app::compiled::kAirframeSets, Board::kAirframe)->settings;
constexpr std::span<const app::Setting> kGainsSettings = find_set(app::compiled::kGainsSets, Board::kGains)->settings;

// Static storage: counted as RAM in the size report, not as stack.
h7::FdcanPort g_can(cm::at<h7::FdcanRegisters>(h7::kFdcan1Address),
                    reinterpret_cast<volatile std::uint32_t*>(h7::kFdcanMessageRamAddress));
h7::TimerPwmOutput g_pwm(cm::at<h7::AdvancedTimerRegisters>(h7::kTim1Address));
// DShot: the burst table in AXI SRAM (DMA1 cannot reach the DTCM; .axi_bss is not zeroed at
// start-up, DshotOutput::start clears it).
[[gnu::section(".axi_bss")]] h7::DshotBurstTable g_dshot_table;
constexpr std::uintptr_t kDshotDmaAddress = Board::kDshotDma.controller == 2U ? h7::kDma2Address : h7::kDma1Address;
h7::DshotOutput g_dshot(cm::at<h7::AdvancedTimerRegisters>(h7::kTim1Address),
                        cm::at<h7::DmaRegisters>(kDshotDmaAddress), cm::at<h7::DmamuxRegisters>(h7::kDmamux1Address),
                        Board::kDshotDma, g_dshot_table);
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
h7::SpiPort g_imu_spi{
    h7::SpiMmio{cm::at<h7::SpiRegisters>(h7::kSpi1Address),
                cm::at<h7::GpioRegisters>(h7::gpio_address(static_cast<unsigned>(Board::kImuPins.chip_select.port))),
                Board::kImuPins.chip_select.number}};
h7::CycleDelay g_delay{{}, Board::kClockPlan.cpu_hz};
h7::Imu g_imu(g_imu_spi, g_delay);
h7::DataReadyLine g_imu_ready(cm::at<h7::ExtiRegisters>(h7::kExtiAddress),
                              cm::at<h7::SyscfgRegisters>(h7::kSyscfgAddress), Board::kImuPins.data_ready);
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
  } else if constexpr (kProtocol == h7::EscProtocol::kDshot600) {
    return h7::DshotEscOutput{&g_dshot};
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

// Parameters: the table (built in main() from the compiled-in defaults: it needs them), the
// sector pair of bank 2 (sectors 6 and 7, reserved in stm32h743.ld), the status a debugger reads.
std::optional<app::ParamTable> g_params;
h7::FlashParamStorage g_flash{h7::FlashMmio{cm::at<h7::FlashBankRegisters>(h7::kFlashBank2RegistersAddress)},
                              h7::FlashPairLayout{}};
static_assert(app::kParamRecordMaxBytes <= h7::kFlashMaxRecordBytes);
h7::BoardParamStatus g_param_status;

void start_pins_and_peripherals() {
  h7::RccRegisters& rcc = cm::at<h7::RccRegisters>(h7::kRccAddress);
  rcc.AHB4ENR = rcc.AHB4ENR | h7::rcc::ahb4enr_gpio_en(static_cast<unsigned>(Board::kCanRx.port)) |
                h7::rcc::ahb4enr_gpio_en(static_cast<unsigned>(Board::kPwmPins[0].port));
  rcc.APB1HENR = rcc.APB1HENR | h7::rcc::kApb1henrFdcanEn;
  rcc.APB2ENR = rcc.APB2ENR | h7::rcc::kApb2enrTim1En;
  if constexpr (Board::kEscProtocol == h7::EscProtocol::kDshot600) {
    rcc.AHB1ENR = rcc.AHB1ENR | (Board::kDshotDma.controller == 2U ? h7::rcc::kAhb1enrDma2En : h7::rcc::kAhb1enrDma1En);
  }
  cm::dsb();
  for (const h7::Pin pin : {Board::kCanRx, Board::kCanTx}) {
    const h7::Signal signal = pin == Board::kCanRx ? h7::Signal::kFdcan1Rx : h7::Signal::kFdcan1Tx;
    h7::configure_alternate(cm::at<h7::GpioRegisters>(h7::gpio_address(static_cast<unsigned>(pin.port))), pin.number,
                            h7::alternate_function(pin, signal), pin == Board::kCanRx);
  }
  if constexpr (kTim1Esc) {
    constexpr std::array<h7::Signal, 4> kChannels{h7::Signal::kTim1Ch1, h7::Signal::kTim1Ch2, h7::Signal::kTim1Ch3,
                                                  h7::Signal::kTim1Ch4};
    for (std::size_t i = 0; i < 4; ++i) {
      const h7::Pin pin = Board::kPwmPins[i];
      h7::configure_alternate(cm::at<h7::GpioRegisters>(h7::gpio_address(static_cast<unsigned>(pin.port))), pin.number,
                              h7::alternate_function(pin, kChannels[i]), false);
    }
  }
}

[[nodiscard]] h7::GpioRegisters& gpio_of(h7::Pin pin) {
  return cm::at<h7::GpioRegisters>(h7::gpio_address(static_cast<unsigned>(pin.port)));
}

// SPI1 and its pins, the data-ready line, the chip's start-up (icm42688.hpp: WHO_AM_I, reset,
// configuration read back, low-noise mode), the estimator's site settings. False on any failure.
bool start_imu_and_estimator(const windhover::estimation::EskfConfig& estimator) {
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
  return g_filter.configure(estimator).ok();
}

// The parameters: the defaults must be flyable (they are what the board flies without a stored
// set); a stored set of this build replaces them (board_params.hpp), and g_param_status says which.
// Not inlined: the defaults' copy and the load's buffers stay out of main()'s frame, which is
// under every step for ever (the stack report's worst path from main).
[[gnu::noinline]] app::ParamTable& start_params(const windhover::control::VehicleParams<float>& airframe,
                                                const windhover::control::ControllerConfig& gains,
                                                const app::LoopConfig& loop) {
  const app::ParamSet defaults = h7::board_param_defaults(airframe, gains, loop);
  if (!app::validate(defaults).ok()) {
    cm::trap(kTrapConfig);
  }
  app::ParamTable& params = g_params.emplace(defaults);
  g_param_status = h7::load_board_params(params, g_flash);
  g_node.attach_params(params);
  return params;
}

// RestartNode (docs/parameters.md, "Restart"): FcNode accepted it while disarmed and answered; the
// board resets 100 ms later (the answer has left the FDCAN Tx FIFO: 16 frames take under 2 ms at
// 1 Mbit/s) once no flash job runs (a reset would cut it: safe, but the SAVE would be lost) and the
// loop is still disarmed, after one last safe command. Then the boot loads the saved set.
// AIRCR = VECTKEY 0x05FA | SYSRESETREQ (Armv7-M ARM B3.2.6).
constexpr std::uint64_t kRestartDelayUs = 100'000U;
std::uint64_t g_restart_at_us = 0;  // 0: no restart accepted yet
void restart_if_asked(std::uint64_t now_us) {
  if (!g_node.restart_requested()) {
    return;
  }
  if (g_restart_at_us == 0) {
    g_restart_at_us = now_us + kRestartDelayUs;
  }
  if (now_us < g_restart_at_us || g_flash.busy() || g_loop.safety().mode() != app::FlightMode::kDisarmed) {
    return;
  }
  g_board.esc.write(windhover::hal::EscCommand{});
  cm::dsb();
  cm::at<cm::ScbRegisters>(cm::kScbAddress).AIRCR = (0x05FAU << 16U) | (1U << 2U);
  cm::dsb();
  for (;;) {
  }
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
  if constexpr (Board::kEscProtocol == h7::EscProtocol::kDshot600) {
    if (!g_dshot.start(Board::kDshot)) {
      cm::trap(kTrapDshot);
    }
  }

  windhover::control::VehicleParams<float> nominal{};
  windhover::control::ControllerConfig config{};
  if (!app::apply_airframe(kAirframeSettings, nominal).ok() || !app::apply_gains(kGainsSettings, config).ok()) {
    cm::trap(kTrapConfig);
  }
  app::LoopConfig loop;
  loop.rate_hz = Board::kLoopRateHz;
  // On the estimate the frame's origin is the first fix, off by the receiver's error: the hold
  // point is where the vehicle arms (MissionFrame, setpoint_source.hpp).
  loop.mission_frame = kEstimate ? app::MissionFrame::kFromArming : app::MissionFrame::kAbsolute;
  loop.pilot.enabled = true;  // the RC receiver arms and selects the mode (flight_board.hpp)
  app::ParamTable& params = start_params(nominal, config, loop);
  const app::ParamSet& active = params.active();
  if constexpr (kEstimate) {
    if (!start_imu_and_estimator(active.estimator)) {
      cm::trap(g_imu.started() ? kTrapEstimator : kTrapImu);
    }
  }
  if (!g_loop.configure(active.airframe, active.controller, active.loop).ok()) {
    cm::trap(kTrapConfig);
  }
  cm::enable_interrupts();
  static volatile bool stop = false;  // never set: the loop runs until power-off
  // Between two steps: accepted parameters into force, one step of a SAVE/ERASE flash job, and
  // a reset when RestartNode was accepted.
  h7::BoardParamService<h7::FlashParamStorage> param_service{params, g_flash, g_param_status};
  g_loop.run(stop, 0, [&param_service] {
    const std::uint64_t now_us = g_board.clock.now_ns() / 1000U;
    param_service.after_step(g_loop, g_node, now_us, [](const windhover::estimation::EskfConfig& c) {
      return kEstimate ? g_filter.configure(c) : windhover::control::ConfigIssue{};
    });
    restart_if_asked(now_us);
  });
  return 0;
}
