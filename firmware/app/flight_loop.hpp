// The flight loop: a fixed-rate step that reads the HAL inputs, checks them, runs
// observer -> controller -> mixer -> ESC map and writes the outputs, behind FlightBoard (hal/board.hpp).
//
// dt is fixed by the configured rate (100 Hz to 8 kHz) and guarded: the controller always
// integrates with 1/rate, and when the sample it flies on does not follow the last flown sample by
// one period (a stall, dropped samples) the observers skip one difference instead of reading the
// gap as a disturbance (Cascade::skip_observer_sample). No allocation after configure(), no
// exceptions, no virtual calls: Board is a template parameter, one per binary.
//
// What it flies comes from a setpoint source (setpoint_source.hpp): without a pilot its mission
// source from arming; with LoopConfig::pilot.enabled on a board with a pilot input
// (hal/pilot_input.hpp) what the pilot selects (the stick hold, or the mission source on the mode
// switch's high position), armed and disarmed by the pilot's switch and by the land detector
// (pilot.hpp, docs/pilot.md).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/app/loop_config.hpp"
#include "firmware/app/loop_supervisor.hpp"
#include "firmware/app/pilot.hpp"
#include "firmware/app/safety.hpp"
#include "firmware/app/setpoint_source.hpp"
#include "firmware/app/state_check.hpp"
#include "firmware/app/telemetry_record.hpp"
#include "firmware/control/cascade.hpp"
#include "hal/board.hpp"
#include "hal/pilot_input.hpp"

namespace windhover::app {

// The controller's input from a checked sample.
[[nodiscard]] inline control::VehicleState to_vehicle_state(const hal::StateSample& s) {
  control::VehicleState v;
  v.attitude_rad = control::Vec3f(s.attitude_rad[0], s.attitude_rad[1], s.attitude_rad[2]);
  v.body_rate_rad_s = control::Vec3f(s.body_rate_rad_s[0], s.body_rate_rad_s[1], s.body_rate_rad_s[2]);
  v.position_m = control::Vec3f(s.position_m[0], s.position_m[1], s.position_m[2]);
  v.velocity_m_s = control::Vec3f(s.velocity_m_s[0], s.velocity_m_s[1], s.velocity_m_s[2]);
  v.rotor_speed_rad_s = s.rotor_speed_rad_s;
  v.rotor_speed_valid = s.rotor_speed_valid;
  return v;
}

// The other way: a state input's sample from a controller state (in-memory boards, replays).
[[nodiscard]] inline hal::StateSample to_state_sample(const control::VehicleState& v, std::uint64_t timestamp_us) {
  hal::StateSample s;
  s.timestamp_us = timestamp_us;
  s.valid = true;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    s.attitude_rad[k] = v.attitude_rad(i);
    s.body_rate_rad_s[k] = v.body_rate_rad_s(i);
    s.position_m[k] = v.position_m(i);
    s.velocity_m_s[k] = v.velocity_m_s(i);
  }
  s.rotor_speed_rad_s = v.rotor_speed_rad_s;
  s.rotor_speed_valid = v.rotor_speed_valid;
  return s;
}

// MissionT is the mission source (setpoint_source.hpp MissionSource): PointHold in the flight
// image, a scripted test mission (sil/missions/ MissionPlayer) in the host programs and tests. It
// is a template parameter, with no default, and the loop owns it by value, as it does Board's
// type: one instantiation per binary, its size known at compile time (the loop stays a static
// object, no allocation), next() a direct call the compiler can inline (no virtual call in the
// step), and no reference whose lifetime the loop would depend on. The flight firmware thereby
// links no mission it is not given.
template <typename Board, typename MissionT>
requires hal::FlightBoard<Board, TelemetryRecord> && MissionSource<MissionT>
class FlightLoop {
 public:
  explicit FlightLoop(Board& board, MissionT mission = MissionT{}) : board_(board), mission_(mission) {}

  // Validates and applies the configuration; on failure nothing changes and the loop stays
  // disarmed. Call before the first step, never from the loop.
  [[nodiscard]] control::ConfigIssue configure(const control::VehicleParams<float>& nominal,
                                               const control::ControllerConfig& gains, const LoopConfig& loop) {
    control::ConfigIssue issue = validate(loop);
    if (!issue.ok()) {
      return issue;
    }
    issue = cascade_.configure(nominal, gains, loop.rate_hz);
    if (!issue.ok()) {
      return issue;
    }
    config_ = loop;
    period_ns_ = loop.period_ns();
    stale_limit_us_ = loop.stale_limit_us();
    weight_N_ = nominal.mass_kg * nominal.gravity_m_s2;
    safety_ = SafetyMonitor(loop.safety, stale_limit_us_);
    supervisor_.configure(period_ns_);
    return issue;
  }

  // Puts parameters the board staged (firmware/app/params.hpp) into force. The board calls it
  // between two steps, never from inside step(), so a step always runs on one consistent set
  // (docs/parameters.md, "Staging"): without `rebuild` only the settings step() reads afresh
  // each time (the state limits, the telemetry interval), armed or not; with it the whole set
  // through configure(), which rebuilds the cascade and the safety monitor and so is refused
  // unless disarmed (the mission frame is kept, as is the mission source: they are not parameters).
  [[nodiscard]] control::ConfigIssue apply_staged(const control::VehicleParams<float>& nominal,
                                                  const control::ControllerConfig& gains, const LoopConfig& loop,
                                                  bool rebuild) {
    if (!rebuild) {
      config_.limits = loop.limits;
      config_.telemetry_every_steps = loop.telemetry_every_steps;
      return control::ConfigIssue{};
    }
    if (safety_.mode() != FlightMode::kDisarmed) {
      return control::ConfigIssue::make("loop", 0.0, 0.0, 0.0,
                                        "not disarmed: configure() would reset the safety monitor");
    }
    LoopConfig c = loop;
    c.mission_frame = config_.mission_frame;
    return configure(nominal, gains, c);
  }

  // One step, started at deadline_ns (the time it was scheduled for; the supervisor measures how
  // late it actually began). Returns the clock at its end.
  std::uint64_t step(std::uint64_t deadline_ns) {
    const std::uint64_t start_ns = board_.clock.now_ns();
    const std::uint64_t now_us = start_ns / 1000U;
    board_.service(now_us);

    hal::StateSample sample;
    const bool have = board_.state.latest(sample);
    last_check_ = check_sample(have, sample, now_us, stale_limit_us_, has_sequence_, last_sequence_, config_.limits);
    if (have && last_check_ != SampleCheck::kStale && last_check_ != SampleCheck::kRepeat) {
      has_sequence_ = true;
      last_sequence_ = sample.sequence;
    }

    SafetyInput in;
    in.request = board_.arming.poll();
    in.sample = last_check_;
    in.now_us = now_us;
    in.sample_time_us = sample.timestamp_us;
    const bool pilot = pilot_enabled();
    if (pilot) {
      pilot_before_safety(in, now_us);
    }
    std::array<float, 3> arming_offset_m{};
    if (in.request == hal::ArmRequest::kArm && last_check_ == SampleCheck::kFresh &&
        safety_.mode() == FlightMode::kDisarmed) {
      arming_offset_m = pilot ? std::array<float, 3>{} : mission_offset_at(sample);
      in.thrust_demand_ratio = thrust_demand_ratio_at_arming(sample, arming_offset_m, pilot);
    }
    const SafetyDecision decision = safety_.update(in);
    if (last_check_ == SampleCheck::kFresh) {
      last_fresh_ = sample;
    }

    if (decision.just_armed) {
      mission_offset_m_ = arming_offset_m;
      mission_.start(arming_offset_m);  // with a pilot, selecting the mission starts it again
      cascade_.reset();
      steps_since_arming_ = 0;
      has_flown_ = false;
      if (pilot) {
        land_.reset();
        pilot_mode_ = PilotMode::kNone;
      }
    }
    if (decision.mode == FlightMode::kArmed) {
      if (pilot) {
        select_pilot_mode(now_us);
      }
      if (decision.fly) {
        fly(sample, now_us);
      }
      // else: a rejected or repeated sample holds the last command, within the safety's time limit
      ++steps_since_arming_;
      ++steps_since_mode_;
    } else {
      pilot_mode_ = PilotMode::kNone;
    }
    command_ = esc_command(decision, command_);  // the safe command whenever not armed
    board_.esc.write(command_);

    ++steps_;
    if (config_.telemetry_every_steps != 0 && steps_ % config_.telemetry_every_steps == 0) {
      publish(now_us, sample);
    }
    const std::uint64_t end_ns = board_.clock.now_ns();
    supervisor_.record(deadline_ns, start_ns, end_ns);
    return end_ns;
  }

  // Runs at the configured rate on absolute deadlines until `stop` becomes true or max_steps
  // steps have run (0: no limit), calling after_step() after each step (a host program's log; the
  // flight code needs nothing there). A step that starts more than a period late moves the
  // schedule (no burst of catch-up steps); the supervisor has counted the overrun.
  template <typename AfterStep>
  void run(const volatile bool& stop, std::uint64_t max_steps, AfterStep&& after_step) {
    std::uint64_t deadline = board_.clock.now_ns() + period_ns_;
    for (std::uint64_t n = 0; !stop && (max_steps == 0 || n < max_steps); ++n) {
      board_.clock.sleep_until_ns(deadline);
      const std::uint64_t now = step(deadline);
      after_step();
      deadline += period_ns_;
      if (now > deadline + period_ns_) {
        deadline = now + period_ns_;
      }
    }
  }
  void run(const volatile bool& stop, std::uint64_t max_steps = 0) {
    run(stop, max_steps, [] {});
  }

  [[nodiscard]] const LoopSupervisor& supervisor() const { return supervisor_; }
  [[nodiscard]] const SafetyMonitor& safety() const { return safety_; }
  [[nodiscard]] const control::Cascade& cascade() const { return cascade_; }
  [[nodiscard]] const hal::EscCommand& command() const { return command_; }
  [[nodiscard]] SampleCheck last_check() const { return last_check_; }
  [[nodiscard]] std::uint64_t steps() const { return steps_; }
  [[nodiscard]] std::uint64_t dt_guard_trips() const { return dt_guard_trips_; }
  [[nodiscard]] const LoopConfig& config() const { return config_; }
  // The setpoint of the last step the controller ran (without a pilot the mission source at its
  // time since arming, in the state's frame).
  [[nodiscard]] const control::Setpoint& setpoint() const { return setpoint_; }
  // Where the mission's origin is in the state's frame: zero for MissionFrame::kAbsolute, else
  // fixed at the last arming (the estimate's position then, minus the mission's start point).
  [[nodiscard]] const std::array<float, 3>& mission_offset_m() const { return mission_offset_m_; }
  // With a pilot (docs/pilot.md): what is flown, whether the RC link is usable, how often the land
  // detector disarmed, and the stick-driven hold point.
  [[nodiscard]] PilotMode pilot_mode() const { return pilot_mode_; }
  [[nodiscard]] bool rc_usable() const { return link_.usable(); }
  [[nodiscard]] std::uint64_t land_disarms() const { return land_disarms_; }
  [[nodiscard]] const StickHold& hold() const { return hold_; }
  // The mission source it was given.
  [[nodiscard]] const MissionT& mission() const { return mission_; }

 private:
  [[nodiscard]] bool pilot_enabled() const {
    if constexpr (hal::HasPilotInput<Board>) {
      return config_.pilot.enabled;
    } else {
      return false;
    }
  }

  // The pilot's part before the safety decision: the link (usable, switch edges), arming by switch
  // with the throttle low, and the land detector's disarm (docs/pilot.md).
  void pilot_before_safety(SafetyInput& in, std::uint64_t now_us) {
    if constexpr (hal::HasPilotInput<Board>) {
      hal::PilotSample p;
      const bool have = board_.pilot.latest(p);
      link_.observe(have, p, now_us, config_.pilot);
      const hal::ArmRequest r = link_.request();
      if (r == hal::ArmRequest::kDisarm) {
        in.request = hal::ArmRequest::kDisarm;
      } else if (r == hal::ArmRequest::kArm && in.request != hal::ArmRequest::kDisarm) {
        in.request = hal::ArmRequest::kArm;
      }
      in.throttle_low = link_.throttle_low(config_.pilot);
      if (safety_.mode() == FlightMode::kArmed && pilot_mode_ != PilotMode::kNone) {
        const bool descent = pilot_mode_ == PilotMode::kRcLossLand ||
                             (pilot_mode_ == PilotMode::kPositionHold && link_.throttle_low(config_.pilot));
        const float thrust_ratio = cascade_.output().demand.thrust_N / weight_N_;
        if (land_.update(now_us, descent, !descent, thrust_ratio, last_fresh_.velocity_m_s[2], config_.pilot)) {
          in.request = hal::ArmRequest::kDisarm;
          ++land_disarms_;
        }
      }
    } else {
      (void)in;
      (void)now_us;
    }
  }

  // The mode the pilot's switch selects, or the RC-loss action while the link is not usable. An
  // RC-loss mode stays after the link comes back until the mode switch is moved.
  void select_pilot_mode(std::uint64_t now_us) {
    PilotMode wanted = pilot_mode_;
    const auto from_switch = [](std::uint8_t position) {
      return position == 2U ? PilotMode::kMission : PilotMode::kPositionHold;
    };
    const bool in_rc_loss = pilot_mode_ == PilotMode::kRcLossLand || pilot_mode_ == PilotMode::kRcLossHold;
    if (!link_.usable()) {
      if (!in_rc_loss) {
        wanted = config_.pilot.rc_loss_action == RcLossAction::kLand ? PilotMode::kRcLossLand : PilotMode::kRcLossHold;
        rc_loss_switch_ = link_.sample().mode_switch;
      }
    } else if (!in_rc_loss || link_.sample().mode_switch != rc_loss_switch_) {
      wanted = from_switch(link_.sample().mode_switch);
    }
    if (wanted != pilot_mode_) {
      enter_pilot_mode(wanted, now_us);
    }
  }

  // Bumpless: the hold point and the mission start where the vehicle is (its last fresh state).
  void enter_pilot_mode(PilotMode mode, std::uint64_t now_us) {
    const std::array<float, 3>& at = last_fresh_.position_m;
    if (mode == PilotMode::kMission) {
      const control::Setpoint start = mission_.first_setpoint();
      mission_offset_m_ = {at[0] - start.x.pos, at[1] - start.y.pos, at[2] - start.z.pos};
      mission_.start(mission_offset_m_);
    } else {
      hold_.start(at, last_fresh_.attitude_rad[2]);
    }
    pilot_mode_ = mode;
    steps_since_mode_ = 0;
    last_setpoint_us_ = now_us;
  }

  [[nodiscard]] control::Setpoint pilot_setpoint(const hal::StateSample& sample, std::uint64_t now_us) {
    SetpointTick tick;
    tick.t_s = static_cast<float>(steps_since_mode_) * cascade_.dt_s();
    // The hold integrates over the time since its last setpoint (a skipped step moves it as far).
    tick.dt_s = static_cast<float>(now_us - last_setpoint_us_) * 1.0e-6F;
    last_setpoint_us_ = now_us;
    switch (pilot_mode_) {
      case PilotMode::kMission:
        return mission_.next(tick);
      case PilotMode::kPositionHold: {
        const StickCommand cmd = stick_command(link_.sample(), sample.attitude_rad[2], config_.pilot);
        tick.velocity_m_s = cmd.velocity_m_s;
        tick.yaw_rate_rad_s = cmd.yaw_rate_rad_s;
        return hold_.next(tick);
      }
      case PilotMode::kRcLossLand:
        tick.velocity_m_s = {0.0F, 0.0F, -config_.pilot.land_speed_m_s};
        return hold_.next(tick);
      case PilotMode::kRcLossHold:
      case PilotMode::kNone:
        break;
    }
    return hold_.next(tick);
  }

  void fly(const hal::StateSample& sample, std::uint64_t now_us) {
    // dt guard: the sample must follow the last flown one by one period (within half a period).
    if (has_flown_) {
      const std::uint64_t gap_us = sample.timestamp_us - last_flown_us_;
      const std::uint64_t period_us = period_ns_ / 1000U;
      if (gap_us > period_us + period_us / 2U || gap_us < period_us / 2U) {
        cascade_.skip_observer_sample();
        ++dt_guard_trips_;
      }
    }
    if (pilot_mode_ != PilotMode::kNone) {
      setpoint_ = pilot_setpoint(sample, now_us);
    } else {
      SetpointTick tick;
      tick.t_s = static_cast<float>(steps_since_arming_) * cascade_.dt_s();
      tick.dt_s = cascade_.dt_s();
      setpoint_ = mission_.next(tick);  // started at arming with mission_offset_m_
    }
    const control::CascadeOutput& out = cascade_.step(to_vehicle_state(sample), setpoint_);
    command_.raw = out.esc_raw;
    command_.armed = true;
    has_flown_ = true;
    last_flown_us_ = sample.timestamp_us;
  }

  // The mission's origin in the state's frame if the loop armed on this sample (MissionFrame,
  // setpoint_source.hpp).
  [[nodiscard]] std::array<float, 3> mission_offset_at(const hal::StateSample& sample) const {
    std::array<float, 3> offset_m{};
    if (config_.mission_frame == MissionFrame::kFromArming) {
      const control::Setpoint start = mission_.first_setpoint();
      offset_m = {sample.position_m[0] - start.x.pos, sample.position_m[1] - start.y.pos,
                  sample.position_m[2] - start.z.pos};
    }
    return offset_m;
  }

  // The thrust the controller would command on the first armed step, over the weight: a dry run
  // of one step from the reset state (the estimates are reset again when arming goes through).
  // With a pilot the first setpoint is where the vehicle is (the hold, or the mission moved there).
  float thrust_demand_ratio_at_arming(const hal::StateSample& sample, const std::array<float, 3>& offset_m,
                                      bool pilot) {
    cascade_.reset();
    control::Setpoint first = shifted(mission_.first_setpoint(), offset_m);
    if (pilot) {
      first = control::Setpoint{};
      first.x.pos = sample.position_m[0];
      first.y.pos = sample.position_m[1];
      first.z.pos = sample.position_m[2];
      first.yaw.pos = sample.attitude_rad[2];
    }
    const float thrust_N = cascade_.step(to_vehicle_state(sample), first).demand.thrust_N;
    cascade_.reset();
    return thrust_N / weight_N_;
  }

  void publish(std::uint64_t now_us, const hal::StateSample& sample) {
    TelemetryRecord r;
    r.time_us = now_us;
    r.step = steps_;
    r.mode = safety_.mode();
    r.failsafe_reason = safety_.failsafe_reason();
    r.last_refusal = safety_.last_refusal();
    r.last_sample = last_check_;
    r.safety = safety_.counters();
    r.overruns = supervisor_.overruns();
    r.rate_violations = supervisor_.rate_violations();
    r.dt_guard_trips = dt_guard_trips_;
    r.exec_max_ns = supervisor_.execution().max_ns;
    r.period_error_max_ns = supervisor_.period_error().max_ns;
    r.position_m = sample.position_m;
    r.attitude_rad = sample.attitude_rad;
    r.esc_raw = command_.raw;
    r.disturbance_estimate = cascade_.status().disturbance_estimate;
    r.thrust_demand_N = cascade_.output().demand.thrust_N;
    (void)board_.telemetry.publish(r);  // non-blocking; the sink counts what it drops
  }

  Board& board_;
  LoopConfig config_{};
  control::Cascade cascade_{};
  SafetyMonitor safety_{};
  LoopSupervisor supervisor_{};
  hal::EscCommand command_{};
  control::Setpoint setpoint_{};
  std::array<float, 3> mission_offset_m_{};
  std::uint64_t period_ns_{1'000'000};
  std::uint64_t stale_limit_us_{3000};
  float weight_N_{1.0F};
  SampleCheck last_check_{SampleCheck::kNone};
  bool has_sequence_{false};
  std::uint32_t last_sequence_{0};
  bool has_flown_{false};
  std::uint64_t last_flown_us_{0};
  std::uint64_t steps_{0};
  std::uint64_t steps_since_arming_{0};
  std::uint64_t dt_guard_trips_{0};
  // With a pilot (pilot.hpp); the mission source also without one.
  hal::StateSample last_fresh_{};
  PilotLink link_{};
  LandDetector land_{};
  MissionT mission_;
  StickHold hold_{};
  PilotMode pilot_mode_{PilotMode::kNone};
  std::uint8_t rc_loss_switch_{0};
  std::uint64_t steps_since_mode_{0};
  std::uint64_t last_setpoint_us_{0};
  std::uint64_t land_disarms_{0};
};

}  // namespace windhover::app
