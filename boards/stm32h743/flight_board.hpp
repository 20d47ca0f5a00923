// The stm32h743 board as the flight loop sees it (hal/board.hpp FlightBoard): the cycle clock,
// the flight controller's DroneCAN node (firmware/app/fc_node.hpp) over FDCAN1, the state input
// board.hpp chose, and the ESC output (DroneCAN RawCommand, or PWM or DShot600 on TIM1).
//
// What is honest about this board today:
//   * state, Board::kStateSource = kEstimate (default): the on-board estimator
//     (firmware/app/estimated_state.hpp on firmware/estimation) on the ICM-42688-P over SPI1 and
//     the barometer, magnetometer and GNSS fixes that node Board::kSensorNodeId sends. Until the
//     estimate is flyable (aligned, with position, velocity and height) the loop refuses to arm.
//     kVehicleState: windhover.sil.VehicleState from node kStateSourceNodeId (hardware in the loop).
//   * arming and modes: by the pilot, through RCInput from node Board::kRcNodeId (a DroneCAN RC
//     receiver): its arm switch with the throttle down arms, its mode switch selects position
//     hold or the mission, RC loss lands (firmware/app/pilot.hpp, docs/pilot.md). Nothing arms
//     without it: ArmingInput never asks by itself.
//   * telemetry: no link on this board: records are counted and dropped.
#pragma once

#include <cstdint>
#include <type_traits>

#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/drivers/cycle_clock.hpp"
#include "boards/stm32h743/drivers/cycle_delay.hpp"
#include "boards/stm32h743/drivers/data_ready_line.hpp"
#include "boards/stm32h743/drivers/dshot_output.hpp"
#include "boards/stm32h743/drivers/fdcan_port.hpp"
#include "boards/stm32h743/drivers/icm42688.hpp"
#include "boards/stm32h743/drivers/pwm_output.hpp"
#include "boards/stm32h743/drivers/spi_port.hpp"
#include "firmware/app/estimated_state.hpp"
#include "firmware/app/fc_node.hpp"
#include "firmware/app/telemetry_record.hpp"
#include "hal/arming_input.hpp"
#include "hal/board.hpp"
#include "hal/pilot_input.hpp"
#include "hal/telemetry.hpp"

namespace windhover::boards::stm32h743 {

using FlightNode = app::FcNode<FdcanPort>;
using Imu = Icm42688<SpiPort, CycleDelay>;
using BoardEstimator = app::EstimatedState<Imu, decltype(app::FcSensorQueues::baro), decltype(app::FcSensorQueues::mag),
                                           decltype(app::FcSensorQueues::gnss), decltype(app::FcSensorQueues::ext)>;

// Board::kVehicleState: the plant's state as the node received it.
struct NodeStateInput {
  FlightNode* node;
  void service(std::uint64_t /*now_us*/) {}
  [[nodiscard]] bool latest(hal::StateSample& out) const { return node->latest(out); }
};

// Board::kEstimate: once per loop period, the IMU's FIFO if its data-ready line fired (polled:
// data_ready_line.hpp says why there is no interrupt handler), the chip's liveness once a second
// (Icm42688::check_alive: a reset or a lost power mode makes it unhealthy and its samples stop, so
// the estimator's IMU timeout fails the estimate), then every queued sample into the estimator.
// The rotor speeds come from the ESC telemetry, as on Linux (boards/linux/fc_board.hpp).
// Templated on the parts so that the host tests run it on the register models
// (tests/boards/stm32h743/estimator_board_test.cpp); the image uses EstimatorStateInput below.
template <typename Node, typename ImuDriver, typename ReadyLine, typename Estimator>
struct BasicEstimatorStateInput {
  static constexpr std::uint64_t kAliveCheckUs = 1'000'000U;
  Node* node;
  ImuDriver* imu;
  ReadyLine* data_ready;
  Estimator* estimator;
  std::uint64_t next_alive_check_us{0};

  void service(std::uint64_t now_us) {
    if (data_ready->take_pending()) {
      imu->on_data_ready(now_us);
    }
    if (now_us >= next_alive_check_us) {
      (void)imu->check_alive();  // counted in the driver's health; the estimate reflects it
      next_alive_check_us = now_us + kAliveCheckUs;
    }
    estimator->service(now_us);
  }
  [[nodiscard]] bool latest(hal::StateSample& out) const {
    if (!estimator->latest(out)) {
      return false;
    }
    node->add_rotor_speeds(out);
    return true;
  }
};
using EstimatorStateInput = BasicEstimatorStateInput<FlightNode, Imu, DataReadyLine, BoardEstimator>;

struct NodeEscOutput {
  FlightNode* node;
  void write(const hal::EscCommand& command) { node->write(command); }
};

struct PwmEscOutput {
  TimerPwmOutput* pwm;
  void write(const hal::EscCommand& command) { pwm->write(command); }
};

struct DshotEscOutput {
  DshotOutput* dshot;
  void write(const hal::EscCommand& command) { dshot->write(command); }
};

// No automatic arming on a real board: the pilot's switch arms (the loop takes it from `pilot`).
struct NoArmingInput {
  [[nodiscard]] hal::ArmRequest poll() const { return hal::ArmRequest::kNone; }
};

// The RC receiver's last RCInput as the node mapped it (hal/pilot_input.hpp).
using NodePilotInput = app::NodePilotInput<FlightNode>;

struct DroppingTelemetry {
  std::uint64_t dropped_records{0};
  std::uint64_t dropped_lines{0};
  bool publish(const app::TelemetryRecord& /*record*/) {
    ++dropped_records;
    return false;
  }
  bool log(hal::LogLevel /*level*/, const char* /*text*/) {
    ++dropped_lines;
    return false;
  }
};

using EscOutputOf =
    std::conditional_t<Board::kEscProtocol == EscProtocol::kDroneCan, NodeEscOutput,
                       std::conditional_t<Board::kEscProtocol == EscProtocol::kPwm, PwmEscOutput, DshotEscOutput>>;
using StateInputOf =
    std::conditional_t<Board::kStateSource == StateSource::kEstimate, EstimatorStateInput, NodeStateInput>;

struct FlightBoard {
  CycleClock clock;
  StateInputOf state;
  EscOutputOf esc;
  NoArmingInput arming;
  DroppingTelemetry telemetry;
  FdcanPort* can;
  FlightNode* node;
  NodePilotInput pilot;

  // Before each step: FDCAN error logging and bus-off recovery, then the node drains the Rx FIFO
  // (state or sensor messages, ESC telemetry, GetNodeInfo) and sends NodeStatus / ArmingStatus
  // when due, then the state input takes what it needs (the IMU and the estimator).
  void service(std::uint64_t now_us) {
    can->service();
    node->service(now_us);
    state.service(now_us);
  }
};

static_assert(hal::FlightBoard<FlightBoard, app::TelemetryRecord>);
static_assert(hal::HasPilotInput<FlightBoard>);

}  // namespace windhover::boards::stm32h743
