// The stm32h743 board's state input on its own sensors, end to end on the host: the ICM-42688-P
// register model behind the H7 SPI peripheral model, read by the board's Icm42688 driver over
// SpiPort on its data-ready line (DataReadyLine on EXTI registers in memory); barometer,
// magnetometer and GNSS as DroneCAN frames from the sensor node into the flight controller's node
// (FcNode); the on-board estimator; and the flight loop with the image's mission source (PointHold)
// and mission frame. The board's
// EstimatorStateInput is the image's (flight_board.hpp), instantiated on the models.
//
// What it shows: the loop refuses the RC receiver's arm switch until the estimate is flyable, then
// arms on the switch (RCInput frames into the node, the image's pilot input), holds where it
// armed, and every layer counted what it should (no SPI error, a sample per millisecond, fixes
// fused). An IMU that stops answering fails safe within the loop's stale limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string_view>

#include "boards/stm32h743/drivers/data_ready_line.hpp"
#include "boards/stm32h743/drivers/icm42688.hpp"
#include "boards/stm32h743/flight_board.hpp"
#include "firmware/app/estimated_state.hpp"
#include "firmware/app/fc_node.hpp"
#include "firmware/app/flight_loop.hpp"
#include "firmware/app/gnss_local.hpp"
#include "firmware/app/sensor_messages.hpp"
#include "firmware/app/settings.hpp"
#include "firmware/estimation/eskf.hpp"
#include "firmware/protocol/messages/rc_input.hpp"
#include "hal/memory/memory_hal.hpp"
#include "tests/app/inject_message.hpp"
#include "tests/boards/stm32h743/icm42688_model.hpp"
#include "tests/boards/stm32h743/spi_peripheral_model.hpp"
#include "windhover/compiled_settings.hpp"

namespace windhover::boards::stm32h743 {
namespace {

using testing::Icm42688Model;
using testing::Icm42688SpiSlave;
using testing::ModelDelay;
using testing::ModelSpiPort;
using testing::SpiModelBus;
using testing::SpiPeripheralModel;

using Port = hal::memory::MemoryCanPort<>;
using Node = app::FcNode<Port>;
using ModelImu = Icm42688<ModelSpiPort, ModelDelay>;
using Estimator = app::EstimatedState<ModelImu, decltype(app::FcSensorQueues::baro), decltype(app::FcSensorQueues::mag),
                                      decltype(app::FcSensorQueues::gnss), decltype(app::FcSensorQueues::ext)>;
using StateInput = BasicEstimatorStateInput<Node, ModelImu, DataReadyLine, Estimator>;

// The pilot input as the image takes it (flight_board.hpp NodePilotInput), on this node type.
using NodePilot = app::NodePilotInput<Node>;

struct TestBoard {
  hal::memory::ManualClock clock;
  StateInput state;
  hal::memory::MemoryEsc esc;
  hal::memory::MemoryArming arming;
  hal::memory::MemoryTelemetry<app::TelemetryRecord> telemetry;
  Node* node;
  NodePilot pilot;
  void service(std::uint64_t now_us) {
    node->service(now_us);
    state.service(now_us);
  }
};
static_assert(hal::FlightBoard<TestBoard, app::TelemetryRecord>);
static_assert(hal::HasPilotInput<TestBoard>);

constexpr std::uint8_t kSensorNode = Board::kSensorNodeId;
constexpr std::uint8_t kRcNode = Board::kRcNodeId;
constexpr unsigned kReadyLine = Board::kImuPins.data_ready.number;

// The vehicle standing still, level, facing north: what each sensor reads, with its noise.
class StandingVehicle {
 public:
  Icm42688Model::Record imu() {
    Icm42688Model::Record r;
    for (std::size_t i = 0; i < 3; ++i) {
      r.gyro[i] = static_cast<std::int16_t>(lsb_(rng_));                         // 0.061 deg/s per LSB
      r.accel[i] = static_cast<std::int16_t>((i == 2 ? 2048 : 0) + lsb_(rng_));  // 2048 LSB/g
    }
    return r;
  }
  hal::BaroSample baro() {
    hal::BaroSample b;
    b.pressure_Pa = 100'129.0F + pa_(rng_);  // ISA at 100 m
    b.temperature_K = 288.0F;
    return b;
  }
  hal::MagSample mag() {
    // 0.5 G at 64 deg inclination, declination 0 (the board's): north and down in body FLU.
    hal::MagSample m;
    m.field_gauss = {0.2192F + mg_(rng_), mg_(rng_), -0.4494F + mg_(rng_)};
    return m;
  }
  hal::GnssSample fix() {
    hal::GnssSample f;
    f.fix_type = hal::GnssFixType::k3D;
    f.position_m = {cm_(rng_), cm_(rng_), cm_(rng_)};
    f.velocity_m_s = {cm_(rng_) * 0.2F, cm_(rng_) * 0.2F, cm_(rng_) * 0.2F};
    f.horizontal_accuracy_m = 1.0F;
    f.vertical_accuracy_m = 2.0F;
    f.speed_accuracy_m_s = 0.1F;
    return f;
  }

 private:
  std::mt19937 rng_{7};
  std::uniform_int_distribution<int> lsb_{-3, 3};
  std::normal_distribution<float> pa_{0.0F, 1.2F};
  std::normal_distribution<float> mg_{0.0F, 0.0003F};
  std::normal_distribution<float> cm_{0.0F, 0.05F};
};

class EstimatorBoard : public ::testing::Test {
 protected:
  void SetUp() override {
    spi_.slave = &slave_;
    ASSERT_EQ(spi_port_.start(Board::kImuSpi, 100'000U), SpiStartError::kNone);
    ASSERT_TRUE(imu_.start(Icm42688Config{}).ok());
    ASSERT_TRUE(ready_.configure());
    estimation::EskfConfig ec;
    ec.mag_declination_rad = Board::kMagDeclinationDeg * 3.14159265F / 180.0F;
    ASSERT_TRUE(filter_.configure(ec).ok());

    const app::SettingSet* airframe = find("iris", app::compiled::kAirframeSets);
    const app::SettingSet* gains = find("iris", app::compiled::kGainsSets);
    ASSERT_NE(airframe, nullptr);
    ASSERT_NE(gains, nullptr);
    control::VehicleParams<float> nominal{};
    control::ControllerConfig config{};
    ASSERT_TRUE(app::apply_airframe(airframe->settings, nominal).ok());
    ASSERT_TRUE(app::apply_gains(gains->settings, config).ok());
    app::LoopConfig loop;
    loop.rate_hz = Board::kLoopRateHz;
    loop.mission_frame = app::MissionFrame::kFromArming;  // as the image sets it on the estimate
    loop.pilot.enabled = true;                            // and its RC receiver arms
    ASSERT_TRUE(loop_.configure(nominal, config, loop).ok());
  }

  template <std::size_t N>
  static const app::SettingSet* find(const char* name, const std::array<app::SettingSet, N>& sets) {
    for (const app::SettingSet& s : sets) {
      if (std::string_view(s.name) == name) {
        return &s;
      }
    }
    return nullptr;
  }

  [[nodiscard]] std::uint64_t now_us() const { return board_.clock.now_ns() / 1000U; }

  // One loop period: the chip's new record and its INT1 edge (unless the IMU is dead), the sensor
  // node's messages when due (50 Hz barometer and magnetometer, 10 Hz GNSS), one step.
  void step(bool imu_alive = true) {
    const std::uint64_t t = now_us();
    if (imu_alive) {
      chip_.push_record(vehicle_.imu());
      exti_.CPUPR1 = exti_.CPUPR1 | (1U << kReadyLine);  // the EXTI latches the rising edge
    }
    if (t % 20'000U == 0U) {
      const hal::BaroSample b = vehicle_.baro();
      app::test::inject(port_, app::to_static_temperature(b), kSensorNode, tid_, t);
      app::test::inject(port_, app::to_static_pressure(b, 1.2F), kSensorNode, tid_, t);
      app::test::inject(port_, app::to_magnetic_field(vehicle_.mag()), kSensorNode, tid_, t);
      tid_ = static_cast<std::uint8_t>((tid_ + 1U) % 32U);
    }
    if (t % 100'000U == 0U) {
      app::test::inject(port_, app::to_fix2(vehicle_.fix(), plane_), kSensorNode, fix_tid_, t);
      fix_tid_ = static_cast<std::uint8_t>((fix_tid_ + 1U) % 32U);
    }
    if (t % 20'000U == 10'000U && rc_alive_) {
      // The receiver at 50 Hz: sticks centred, throttle down, position hold, the arm switch as set.
      dronecan::RcInput rc;
      const std::uint16_t arm_us = arm_switch_ ? 2000U : 1000U;
      for (const std::uint16_t us : {std::uint16_t{1500}, std::uint16_t{1500}, std::uint16_t{1000}, std::uint16_t{1500},
                                     arm_us, std::uint16_t{1000}}) {
        (void)rc.rcin.push_back(us);
      }
      app::test::inject(port_, rc, kRcNode, rc_tid_, t);
      rc_tid_ = static_cast<std::uint8_t>((rc_tid_ + 1U) % 32U);
    }
    chip_.now_us = t;
    loop_.step(board_.clock.now_ns());
    // CPUPR1 is write-1-to-clear: a 1 the driver wrote there cleared the latch.
    exti_.CPUPR1 = 0U;
    board_.clock.advance_ns(1'000'000U);
  }

  Icm42688Model chip_{};
  Icm42688SpiSlave slave_{chip_};
  SpiPeripheralModel spi_{};
  ModelSpiPort spi_port_{SpiModelBus{&spi_}};
  ModelDelay delay_{&chip_};
  ModelImu imu_{spi_port_, delay_};
  ExtiRegisters exti_{};
  SyscfgRegisters syscfg_{};
  DataReadyLine ready_{exti_, syscfg_, Board::kImuPins.data_ready};
  Port port_{};
  std::unique_ptr<Node> node_ = std::make_unique<Node>(port_, [] {
    app::FcNodeConfig c;
    c.sensor_node_id = kSensorNode;
    c.gnss_delay_us = Board::kGnssDelayUs;
    c.rc_node_id = kRcNode;
    return c;
  }());
  estimation::Eskf filter_{};
  Estimator estimator_{
      filter_, imu_, node_->sensors().baro, node_->sensors().mag, node_->sensors().gnss, node_->sensors().ext};
  TestBoard board_{
      {}, StateInput{node_.get(), &imu_, &ready_, &estimator_}, {}, {}, {}, node_.get(), NodePilot{node_.get()}};
  using Loop = app::FlightLoop<TestBoard, app::PointHold>;  // the image's (boards/stm32h743/app/main.cpp)
  std::unique_ptr<Loop> loop_owner_ = std::make_unique<Loop>(board_);
  Loop& loop_ = *loop_owner_;
  StandingVehicle vehicle_{};
  app::LocalTangentPlane plane_{app::GeodeticOrigin{47.397742, 8.545594, 488.0}};
  std::uint8_t tid_{0};
  std::uint8_t fix_tid_{0};
  std::uint8_t rc_tid_{0};
  bool arm_switch_{false};
  bool rc_alive_{true};
};

TEST_F(EstimatorBoard, ArmsOnItsOwnSensorsOnceTheEstimateIsFlyableAndHoldsWhereItArmed) {
  board_.clock.set_ns(1'000'000'000ULL);  // the board has been up for a second
  std::uint64_t armed_at_step = 0;
  std::uint64_t refusals_before = 0;
  for (std::uint64_t k = 0; k < 6000 && armed_at_step == 0; ++k) {
    arm_switch_ = (k / 100U) % 2U == 1U;  // a pilot flipping the arm switch every 100 ms
    step();
    if (loop_.safety().mode() == app::FlightMode::kArmed) {
      armed_at_step = k;
    } else {
      refusals_before = loop_.safety().counters().arm_refusals;
    }
  }
  ASSERT_NE(armed_at_step, 0U) << "never armed; last refusal " << app::to_string(loop_.safety().last_refusal());
  // The switch's edges were refused while the filter aligned (1 s) and waited for its first fix;
  // armed within 3 s of power-on, on an edge. Arming before the estimate had position, velocity
  // and height would be the bug this catches.
  EXPECT_GE(refusals_before, 5U);
  // On the first RCInput (50 Hz) after the switch went on: within 20 ms of the flip.
  EXPECT_GE(armed_at_step % 200U, 100U);
  EXPECT_LT(armed_at_step % 200U, 120U);
  EXPECT_LE(armed_at_step, 3000U);
  const estimation::Health h = estimator_.health();
  EXPECT_TRUE(app::flyable(h));
  EXPECT_GE(h.accepted[static_cast<std::size_t>(estimation::Sensor::kMag)], 1U);

  // Position hold (the mode switch low): the hold point is where the estimate put the vehicle.
  hal::StateSample s;
  ASSERT_TRUE(board_.state.latest(s));
  EXPECT_EQ(loop_.pilot_mode(), app::PilotMode::kPositionHold);
  EXPECT_NEAR(loop_.setpoint().z.pos, s.position_m[2], 0.05F);
  EXPECT_NEAR(loop_.setpoint().x.pos, s.position_m[0], 0.05F);
  EXPECT_TRUE(board_.esc.last().armed);

  // Two more seconds armed on the bench (switch kept on): the estimate stays flyable, no failsafe.
  arm_switch_ = true;
  for (int k = 0; k < 2000; ++k) {
    step();
  }
  EXPECT_EQ(loop_.safety().mode(), app::FlightMode::kArmed);
  EXPECT_EQ(loop_.safety().counters().failsafes, 0U);
  const estimation::Health later = estimator_.health();
  EXPECT_TRUE(app::flyable(later));
  EXPECT_GE(later.accepted[static_cast<std::size_t>(estimation::Sensor::kBaro)], 50U);  // 50 Hz for 2 s
  EXPECT_GE(later.accepted[static_cast<std::size_t>(estimation::Sensor::kGnssPosition)], 15U);
  EXPECT_EQ(later.rejected[static_cast<std::size_t>(estimation::Sensor::kGnssPosition)], 0U);

  // Every layer saw what it should: a sample per millisecond through the SPI, no error.
  const std::uint64_t steps = loop_.steps();
  EXPECT_GE(imu_.counters().samples + 2U, steps);
  EXPECT_EQ(imu_.counters().spi_errors, 0U);
  EXPECT_EQ(imu_.counters().bad_packets, 0U);
  EXPECT_EQ(spi_port_.counters().timeouts + spi_port_.counters().overruns + spi_port_.counters().rejected, 0U);
  EXPECT_GE(node_->counters().gnss_fixes, steps / 100U - 1U);
  EXPECT_EQ(node_->counters().decode_failures, 0U);
  EXPECT_TRUE(imu_.healthy());
}

TEST_F(EstimatorBoard, AnImuThatStopsFailsSafeWithinTheStaleLimit) {
  board_.clock.set_ns(1'000'000'000ULL);
  for (std::uint64_t k = 0; k < 3000; ++k) {
    arm_switch_ = k >= 2000U;  // on once the estimate is flyable
    step();
  }
  ASSERT_EQ(loop_.safety().mode(), app::FlightMode::kArmed);
  // The chip stops: no more records, no more edges. The estimate's time is its last IMU sample's,
  // so the loop's own staleness check (3 periods by default) ends the flight, long before the
  // estimator's IMU timeout (50 ms) would mark it unhealthy. Judged by time.
  const std::uint64_t stopped_us = now_us();
  std::uint64_t failsafe_us = 0;
  for (int k = 0; k < 1000 && failsafe_us == 0; ++k) {
    step(false);
    if (loop_.safety().mode() == app::FlightMode::kFailsafe) {
      failsafe_us = now_us();
    }
  }
  ASSERT_NE(failsafe_us, 0U) << "no failsafe within 1 s of the IMU stopping";
  const std::uint64_t stale_limit_us = app::LoopConfig{}.stale_limit_us();
  EXPECT_LE(failsafe_us - stopped_us, stale_limit_us + 2'000U);
  EXPECT_EQ(loop_.safety().failsafe_reason(), app::FailsafeReason::kStateStale);
  EXPECT_FALSE(board_.esc.last().armed);
  EXPECT_EQ(board_.esc.last().raw, (std::array<std::int16_t, 4>{0, 0, 0, 0}));
  // And the estimator says why, once its own timeout has passed.
  for (int k = 0; k < 60; ++k) {
    step(false);
  }
  EXPECT_TRUE(estimator_.health().imu_timed_out);
  EXPECT_FALSE(app::flyable(estimator_.health()));
}

}  // namespace
}  // namespace windhover::boards::stm32h743
