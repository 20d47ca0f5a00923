// The stm32h743 board as the flight loop sees it (hal/board.hpp FlightBoard): the cycle clock,
// and the flight controller's DroneCAN node (firmware/app/fc_node.hpp) over FDCAN1 for the state
// input and the ESC output; PWM on TIM1 instead when the board description says so.
//
// What is honest about this board today:
//   * state: windhover.sil.VehicleState from node kStateSourceNodeId over CAN. Nothing on a real
//     airframe publishes it yet (the estimator is not part of this project); until something
//     does, latest() has no sample and the loop stays disarmed.
//   * arming: no arming source is wired (no safety switch, no arming command): poll() never
//     asks to arm, so the loop always writes the safe command. Adding one = an ArmingInput here.
//   * telemetry: no link on this board: records are counted and dropped.
#pragma once

#include <cstdint>
#include <type_traits>

#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/drivers/cycle_clock.hpp"
#include "boards/stm32h743/drivers/fdcan_port.hpp"
#include "boards/stm32h743/drivers/pwm_output.hpp"
#include "firmware/app/fc_node.hpp"
#include "firmware/app/telemetry_record.hpp"
#include "hal/arming_input.hpp"
#include "hal/board.hpp"
#include "hal/telemetry.hpp"

namespace windhover::boards::stm32h743 {

using FlightNode = app::FcNode<FdcanPort>;

struct NodeStateInput {
  FlightNode* node;
  [[nodiscard]] bool latest(hal::StateSample& out) const { return node->latest(out); }
};

struct NodeEscOutput {
  FlightNode* node;
  void write(const hal::EscCommand& command) { node->write(command); }
};

struct PwmEscOutput {
  TimerPwmOutput* pwm;
  void write(const hal::EscCommand& command) { pwm->write(command); }
};

// No arming source on this board yet (see above).
struct NoArmingInput {
  [[nodiscard]] hal::ArmRequest poll() const { return hal::ArmRequest::kNone; }
};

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

using EscOutputOf = std::conditional_t<Board::kEscProtocol == EscProtocol::kDroneCan, NodeEscOutput, PwmEscOutput>;

struct FlightBoard {
  CycleClock clock;
  NodeStateInput state;
  EscOutputOf esc;
  NoArmingInput arming;
  DroppingTelemetry telemetry;
  FdcanPort* can;
  FlightNode* node;

  // Before each step: FDCAN error logging and bus-off recovery, then the node drains the Rx FIFO
  // (state, ESC telemetry, GetNodeInfo) and sends NodeStatus / ArmingStatus when due.
  void service(std::uint64_t now_us) {
    can->service();
    node->service(now_us);
  }
};

static_assert(hal::FlightBoard<FlightBoard, app::TelemetryRecord>);

}  // namespace windhover::boards::stm32h743
