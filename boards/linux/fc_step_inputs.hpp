// What one step of the flight loop consumed, as it read it, for windhover-replay (docs/ulog.md,
// "Replay"): the clock at the step's start, the arming request, the state sample (whether the
// input had one, and the sample as the loop got it), and the pilot sample when the loop read one.
// FlightLoop::step() reads nothing else that its outputs depend on (the clock at its end goes to
// the supervisor's timing only), so these, the parameters and the mission reproduce every output.
//
// The board's parts are wrapped (Recording*) so that each keeps what it last handed the loop; the
// board's service(), which the loop calls right after reading the clock at the step's start, marks
// the step's beginning (begin_step()). One list of fields (for_each_input_field) is both what
// windhover-fc writes to windhover_fc_input and what windhover-replay reads back.
//
// With the on-board estimate the state sample is the estimator's output; the estimator's own
// inputs, the sensor samples it took from its queues in the step (EstimatedState::service()), are
// recorded too (RecordedSensors) and logged one message per sample (windhover_fc_imu, _baro,
// _mag, _gnss, _ext), so that the replay can run the estimator again.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "hal/arming_input.hpp"
#include "hal/pilot_input.hpp"
#include "hal/sensor_fields.hpp"
#include "hal/sensor_input.hpp"
#include "hal/state_input.hpp"

namespace windhover::fc {

struct StepInputs {
  std::uint64_t step_time_ns{0};  // the clock at the step's start
  std::uint8_t arm_request{0};    // hal::ArmRequest
  bool have_state{false};         // the state input's latest() result
  hal::StateSample state{};       // as latest() left it (also when it returned false)
  bool pilot_read{false};         // the loop read the pilot input (LoopConfig::pilot.enabled)
  bool have_pilot{false};
  hal::PilotSample pilot{};
};

// (name, field&) for every field, in the topic's order; Inputs is StepInputs or const StepInputs.
// Field types: std::uint64_t, std::uint32_t, std::uint8_t, bool, float.
template <typename Inputs, typename Visitor>
void for_each_input_field(Inputs& in, Visitor&& v) {
  static constexpr std::array<const char*, 3> kAtt{"roll_rad", "pitch_rad", "yaw_rad"};
  static constexpr std::array<const char*, 3> kRate{"p_rad_s", "q_rad_s", "r_rad_s"};
  static constexpr std::array<const char*, 3> kPos{"x_m", "y_m", "z_m"};
  static constexpr std::array<const char*, 3> kVel{"vx_m_s", "vy_m_s", "vz_m_s"};
  static constexpr std::array<const char*, 4> kRotor{"omega1_rad_s", "omega2_rad_s", "omega3_rad_s", "omega4_rad_s"};
  v("step_time_ns", in.step_time_ns);
  v("arm_request", in.arm_request);
  v("have_state", in.have_state);
  auto& s = in.state;
  v("state_timestamp_us", s.timestamp_us);
  v("state_sequence", s.sequence);
  v("state_valid", s.valid);
  for (std::size_t i = 0; i < 3; ++i) v(kAtt[i], s.attitude_rad[i]);
  for (std::size_t i = 0; i < 3; ++i) v(kRate[i], s.body_rate_rad_s[i]);
  for (std::size_t i = 0; i < 3; ++i) v(kPos[i], s.position_m[i]);
  for (std::size_t i = 0; i < 3; ++i) v(kVel[i], s.velocity_m_s[i]);
  for (std::size_t i = 0; i < 4; ++i) v(kRotor[i], s.rotor_speed_rad_s[i]);
  v("rotor_speed_valid", s.rotor_speed_valid);
  v("pilot_read", in.pilot_read);
  v("have_pilot", in.have_pilot);
  auto& p = in.pilot;
  v("pilot_timestamp_us", p.timestamp_us);
  v("pilot_sequence", p.sequence);
  v("pilot_roll", p.roll);
  v("pilot_pitch", p.pitch);
  v("pilot_yaw", p.yaw);
  v("pilot_throttle", p.throttle);
  v("pilot_arm_switch", p.arm_switch);
  v("pilot_mode_switch", p.mode_switch);
  v("pilot_receiver_failsafe", p.receiver_failsafe);
  v("pilot_valid", p.valid);
}

// A sensor sample's fields: hal/sensor_fields.hpp (windhover-plant logs the samples it sends with
// the same lists).
using hal::for_each_baro_field;
using hal::for_each_ext_field;
using hal::for_each_gnss_field;
using hal::for_each_imu_field;
using hal::for_each_mag_field;

// A sensor queue that keeps what the estimator took from it in the step. A step takes at most a
// queue's capacity (the board's queues hold 4 to 16 samples: firmware/app/fc_node.hpp
// FcSensorQueues, sil/plant/raw_sensors.hpp), so kMaxPerStep loses none; `unrecorded` counts any.
template <typename Queue, typename Sample>
struct RecordingQueue {
  static constexpr std::size_t kMaxPerStep = 16;
  Queue* queue;
  std::array<Sample, kMaxPerStep> taken_samples{};
  std::size_t count{0};
  std::uint64_t unrecorded{0};
  bool next(Sample& out) {
    if (!queue->next(out)) return false;
    if (count < kMaxPerStep) {
      taken_samples[count++] = out;
    } else {
      ++unrecorded;
    }
    return true;
  }
  [[nodiscard]] std::span<const Sample> taken() const { return {taken_samples.data(), count}; }
};

// The estimator's five inputs, recorded; begin_step() from the state input's service().
template <typename ImuQ, typename BaroQ, typename MagQ, typename GnssQ, typename ExtQ>
struct RecordedSensors {
  RecordingQueue<ImuQ, hal::ImuSample> imu;
  RecordingQueue<BaroQ, hal::BaroSample> baro;
  RecordingQueue<MagQ, hal::MagSample> mag;
  RecordingQueue<GnssQ, hal::GnssSample> gnss;
  RecordingQueue<ExtQ, hal::ExtPositionSample> ext;
  void begin_step() { imu.count = baro.count = mag.count = gnss.count = ext.count = 0; }
  [[nodiscard]] std::uint64_t unrecorded() const {
    return imu.unrecorded + baro.unrecorded + mag.unrecorded + gnss.unrecorded + ext.unrecorded;
  }
};

// A clock that keeps its last reading: the loop reads it first thing in a step.
template <typename Clock>
struct RecordingClock {
  Clock inner;
  mutable std::uint64_t last_read_ns{0};
  [[nodiscard]] std::uint64_t now_ns() const {
    last_read_ns = inner.now_ns();
    return last_read_ns;
  }
  void sleep_until_ns(std::uint64_t deadline_ns) { inner.sleep_until_ns(deadline_ns); }
};

template <typename State>
struct RecordingState {
  State inner;
  mutable bool have{false};
  mutable hal::StateSample last{};
  [[nodiscard]] bool latest(hal::StateSample& out) const {
    have = inner.latest(out);
    last = out;
    return have;
  }
};

template <typename Arming>
struct RecordingArming {
  Arming inner;
  hal::ArmRequest last{hal::ArmRequest::kNone};
  [[nodiscard]] hal::ArmRequest poll() {
    last = inner.poll();
    return last;
  }
};

template <typename Pilot>
struct RecordingPilot {
  Pilot inner;
  mutable bool read{false};
  mutable bool have{false};
  mutable hal::PilotSample last{};
  [[nodiscard]] bool latest(hal::PilotSample& out) const {
    read = true;
    have = inner.latest(out);
    last = out;
    return have;
  }
};

// What a board with these parts handed the loop: start_ns is the clock reading its service()
// took at the step's start (begin_step()).
struct InputRecorder {
  std::uint64_t start_ns{0};

  // From the board's service(): the clock's last reading is the step's start; the pilot input
  // has not been read in this step yet; an arming input that is not polled asks nothing.
  template <typename Board>
  void begin_step(Board& b) {
    start_ns = b.clock.last_read_ns;
    b.arming.last = hal::ArmRequest::kNone;
    b.pilot.read = false;
    b.pilot.have = false;
    b.pilot.last = hal::PilotSample{};
  }

  template <typename Board>
  [[nodiscard]] StepInputs inputs(const Board& b) const {
    StepInputs in;
    in.step_time_ns = start_ns;
    in.arm_request = static_cast<std::uint8_t>(b.arming.last);
    in.have_state = b.state.have;
    in.state = b.state.last;
    in.pilot_read = b.pilot.read;
    in.have_pilot = b.pilot.have;
    in.pilot = b.pilot.last;
    return in;
  }
};

}  // namespace windhover::fc
