// The Linux board of windhover-fc: a SocketCAN port, the flight controller's DroneCAN node as state
// input, ESC output and pilot input (RCInput, read only with --pilot rc), a one-shot automatic
// arming input (off with --pilot rc: the pilot's switch arms), and either the real clock (real
// time) or a lockstep clock that advances one period per state the plant sends.
#pragma once

#include <cstdint>

#include "boards/linux/fc_step_inputs.hpp"
#include "firmware/app/dna_server.hpp"
#include "firmware/app/estimated_state.hpp"
#include "firmware/app/fc_node.hpp"
#include "firmware/app/telemetry_record.hpp"
#include "hal/can.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/linux/socketcan_port.hpp"
#include "hal/linux/stream_telemetry.hpp"

namespace windhover::boards::linux_board {

using hal::posix::SocketCanPort;

// With the dynamic node ID allocator (docs/dna.md), attached when --dna-table is given.
using Node = app::FcNode<SocketCanPort, app::DnaServer>;

// The estimator's inputs, the node's sensor queues, read through RecordedSensors (fc_step_inputs.hpp).
using NodeSensors = fc::RecordedSensors<decltype(app::FcSensorQueues::imu), decltype(app::FcSensorQueues::baro),
                                        decltype(app::FcSensorQueues::mag), decltype(app::FcSensorQueues::gnss),
                                        decltype(app::FcSensorQueues::ext)>;

// The state input: the plant's VehicleState as the node received it ...
struct NodeState {
  Node* node{nullptr};
  void service(std::uint64_t /*now_us*/) {}
  [[nodiscard]] bool latest(hal::StateSample& out) const { return node->latest(out); }
  [[nodiscard]] const NodeSensors* recorded() const { return nullptr; }  // no estimator, no sensors
};

// ... or the on-board estimator on the node's sensor queues, with the ESC telemetry's rotor speeds.
// The estimator reads the queues through NodeSensors, which keeps each step's samples for the
// ULog file (windhover-replay runs the estimator again on them: docs/ulog.md, "Replay").
using NodeEstimator =
    app::EstimatedState<decltype(NodeSensors::imu), decltype(NodeSensors::baro), decltype(NodeSensors::mag),
                        decltype(NodeSensors::gnss), decltype(NodeSensors::ext)>;
struct EstimatorState {
  Node* node{nullptr};
  NodeEstimator* estimator{nullptr};
  NodeSensors* sensors{nullptr};
  void service(std::uint64_t now_us) {
    sensors->begin_step();
    estimator->service(now_us);
  }
  [[nodiscard]] const NodeSensors* recorded() const { return sensors; }
  [[nodiscard]] bool latest(hal::StateSample& out) const {
    if (!estimator->latest(out)) {
      return false;
    }
    node->add_rotor_speeds(out);
    return true;
  }
};
struct NodeEsc {
  Node* node{nullptr};
  void write(const hal::EscCommand& c) const { node->write(c); }
};
// The pilot input: the RC node's RCInput as the node mapped it (docs/pilot.md).
using NodePilot = app::NodePilotInput<Node>;

// Requests arming every 100 ms until the loop has armed once; never again after that, so a
// failsafe is never left by itself (safety.hpp: only a disarm leaves it).
class AutoArm {
 public:
  explicit AutoArm(bool enabled, std::uint64_t not_before_us) : enabled_(enabled), not_before_us_(not_before_us) {}
  [[nodiscard]] hal::ArmRequest poll() {
    if (!enabled_ || done_ || now_us_ < not_before_us_ || now_us_ < next_us_) {
      return hal::ArmRequest::kNone;
    }
    next_us_ = now_us_ + 100'000U;
    return hal::ArmRequest::kArm;
  }
  void update(std::uint64_t now_us, bool armed) {
    now_us_ = now_us;
    done_ = done_ || armed;
  }

 private:
  bool enabled_;
  std::uint64_t not_before_us_;
  bool done_{false};
  std::uint64_t now_us_{0};
  std::uint64_t next_us_{0};
};

// Lockstep: sleep_until_ns() returns when the plant has sent its next state (or after
// `plant_timeout_ms` of wall time without one: the loop then sees the state go stale and fails
// safe, so nothing hangs), and time is the deadline: one period per state.
class LockstepClock {
 public:
  LockstepClock(SocketCanPort* can, Node* node, std::int64_t plant_timeout_ms)
      : can_(can), node_(node), timeout_ms_(plant_timeout_ms) {}
  [[nodiscard]] std::uint64_t now_ns() const { return now_ns_; }
  void sleep_until_ns(std::uint64_t deadline_ns) {
    const std::uint32_t seen = node_->last_state_sequence();
    const bool had_state = node_->has_state();
    // The timeout counts idle 10 ms waits rather than reading the clock: inside user-mode Linux
    // a clock read is a system call of tens of microseconds, and this runs every step. Frames
    // that wake the wait without bringing the new state (other nodes' traffic, a babbling node)
    // must not hold the timeout off, or the loop would wait for as long as they keep coming
    // (tests/faults: lockstep_babble): from the first such wake-up on, the clock measures it.
    std::int64_t idle_ms = 0;
    std::uint64_t busy_since_ns = 0;
    while (true) {
      node_->service(deadline_ns / 1000U);
      if (node_->has_state() && (!had_state || node_->last_state_sequence() != seen)) {
        break;
      }
      if (!can_->wait_readable(10'000)) {
        idle_ms += 10;
      } else {
        const std::uint64_t now_ns = wall_.now_ns();
        busy_since_ns = busy_since_ns == 0 ? now_ns : busy_since_ns;
        if (idle_ms + static_cast<std::int64_t>((now_ns - busy_since_ns) / 1'000'000U) >= timeout_ms_) {
          break;
        }
      }
      if (idle_ms >= timeout_ms_) {
        break;
      }
    }
    now_ns_ = deadline_ns;
  }

 private:
  SocketCanPort* can_;
  Node* node_;
  std::int64_t timeout_ms_;
  hal::posix::MonotonicClock wall_{};
  std::uint64_t now_ns_{1'000'000'000ULL};
};

// The clock, state, arming and pilot inputs keep what they last handed the loop, so that each
// step's inputs can be logged for windhover-replay (fc_step_inputs.hpp, docs/ulog.md "Replay").
template <typename Clock, typename State = NodeState>
struct FcBoard {
  fc::RecordingClock<Clock> clock;
  fc::RecordingState<State> state;
  NodeEsc esc;
  fc::RecordingArming<AutoArm> arming;
  hal::posix::StreamTelemetry<app::TelemetryRecord>& telemetry;
  Node* node{nullptr};
  fc::RecordingPilot<NodePilot> pilot;

  // The loop calls it right after reading the clock at the step's start.
  void service(std::uint64_t now_us) {
    recorder.begin_step(*this);
    node->service(now_us);
    state.inner.service(now_us);
    arming.inner.update(now_us, armed_seen);
  }
  // What the last step read.
  [[nodiscard]] fc::StepInputs inputs() const { return recorder.inputs(*this); }
  bool armed_seen{false};
  fc::InputRecorder recorder{};
};

}  // namespace windhover::boards::linux_board
