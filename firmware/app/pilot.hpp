// Flying with a pilot (docs/pilot.md): arming by switch, the stick-driven hold and the mission
// source selected by the mode switch, RC loss, and the land detector that disarms after landing.
// The flight loop runs this only when LoopConfig::pilot.enabled and its board has a pilot input
// (hal/pilot_input.hpp); otherwise it flies its mission source from arming exactly as before.
//
// Every rule here is judged by time (the loop's clock, microseconds), never by a count of steps,
// so it holds at every loop rate (docs/pilot.md, "Judged by time").
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/control/config_check.hpp"
#include "hal/arming_input.hpp"
#include "hal/pilot_input.hpp"

namespace windhover::app {

enum class RcLossAction : std::uint8_t { kLand = 0, kHold = 1 };

// What the vehicle flies while armed with a pilot.
enum class PilotMode : std::uint8_t {
  kNone = 0,          // no pilot (the mission source from arming), or disarmed
  kPositionHold = 1,  // sticks move the hold point (mode switch low or middle)
  kMission = 2,       // the mission source, started where the vehicle is (mode switch high)
  kRcLossLand = 3,    // RC lost: descend at land_speed_m_s where it is, disarm on touchdown
  kRcLossHold = 4,    // RC lost: hold where it is
};

[[nodiscard]] inline const char* to_string(PilotMode m) {
  switch (m) {
    case PilotMode::kNone:
      return "none";
    case PilotMode::kPositionHold:
      return "position hold";
    case PilotMode::kMission:
      return "mission";
    case PilotMode::kRcLossLand:
      return "rc-loss land";
    case PilotMode::kRcLossHold:
      return "rc-loss hold";
  }
  return "?";
}

// docs/pilot.md gives each default with its source (PX4, ArduPilot).
struct PilotConfig {
  bool enabled{false};
  float max_horizontal_speed_m_s{2.0F};  // full stick (PX4 MPC_VEL_MANUAL is 10; a small field here)
  float max_climb_m_s{1.5F};             // full throttle
  float max_descent_m_s{1.0F};           // zero throttle
  float max_yaw_rate_rad_s{1.5F};        // full yaw stick
  float stick_deadband{0.05F};           // |stick| below this commands nothing
  float arm_max_throttle{0.1F};          // arming needs the throttle at or below this
  float rc_loss_timeout_s{0.5F};         // no usable RCInput this long: RC lost (PX4 COM_RC_LOSS_T 0.5 s)
  RcLossAction rc_loss_action{RcLossAction::kLand};
  float land_speed_m_s{0.7F};  // RC-loss descent (PX4 MPC_LAND_SPEED 0.7 m/s)
  // Land detector: descent asked for (throttle at or below arm_max_throttle in position hold, or
  // the RC-loss land), thrust demand below land_max_thrust_ratio x weight and vertical speed below
  // land_max_speed_m_s, all held together for land_time_s (after a climb was asked for since
  // arming) or preflight_disarm_s (never asked for one: armed and left on the ground).
  float land_max_thrust_ratio{0.5F};
  float land_max_speed_m_s{0.25F};  // PX4 LNDMC_Z_VEL_MAX 0.25 m/s
  float land_time_s{2.0F};          // PX4 COM_DISARM_LAND 2 s (its 1 s detector inside)
  float preflight_disarm_s{10.0F};  // PX4 COM_DISARM_PRFLT 10 s, ArduPilot DISARM_DELAY 10 s
};

template <typename Config, typename F>
void for_each_pilot_field(Config& c, F&& f) {
  f("pilot.enabled", c.enabled);
  f("pilot.max_horizontal_speed_m_s", c.max_horizontal_speed_m_s, 0.1, 20.0);
  f("pilot.max_climb_m_s", c.max_climb_m_s, 0.1, 10.0);
  f("pilot.max_descent_m_s", c.max_descent_m_s, 0.1, 10.0);
  f("pilot.max_yaw_rate_rad_s", c.max_yaw_rate_rad_s, 0.1, 6.0);
  f("pilot.stick_deadband", c.stick_deadband, 0.0, 0.5);
  f("pilot.arm_max_throttle", c.arm_max_throttle, 0.0, 0.3);
  f("pilot.rc_loss_timeout_s", c.rc_loss_timeout_s, 0.05, 10.0);
  f("pilot.land_speed_m_s", c.land_speed_m_s, 0.1, 3.0);
  f("pilot.land_max_thrust_ratio", c.land_max_thrust_ratio, 0.05, 0.95);
  f("pilot.land_max_speed_m_s", c.land_max_speed_m_s, 0.05, 2.0);
  f("pilot.land_time_s", c.land_time_s, 0.1, 30.0);
  f("pilot.preflight_disarm_s", c.preflight_disarm_s, 0.1, 600.0);
}

// A stick past the deadband, rescaled to reach 1 at the end.
[[nodiscard]] inline float deadbanded(float v, float deadband) {
  const float a = std::fabs(v) - deadband;
  if (a <= 0.0F) {
    return 0.0F;
  }
  const float s = a / (1.0F - deadband);
  return v < 0.0F ? -s : s;
}

// Stick commands in the world frame (x, y horizontal, z up; yaw counter-clockwise from above):
// pitch forward moves along the heading, roll right to the heading's right, throttle above
// centre climbs, yaw right turns clockwise. The horizontal speed is at most the maximum on a
// diagonal too.
struct StickCommand {
  std::array<float, 3> velocity_m_s{};
  float yaw_rate_rad_s{0.0F};
};

[[nodiscard]] inline StickCommand stick_command(const hal::PilotSample& p, float yaw_rad, const PilotConfig& c) {
  const float forward = deadbanded(p.pitch, c.stick_deadband);
  const float right = deadbanded(p.roll, c.stick_deadband);
  float scale = c.max_horizontal_speed_m_s;
  const float norm = std::sqrt(forward * forward + right * right);
  if (norm > 1.0F) {
    scale /= norm;
  }
  const float cy = std::cos(yaw_rad);
  const float sy = std::sin(yaw_rad);
  StickCommand cmd;
  cmd.velocity_m_s[0] = scale * (forward * cy + right * sy);
  cmd.velocity_m_s[1] = scale * (forward * sy - right * cy);
  const float up = deadbanded(2.0F * p.throttle - 1.0F, c.stick_deadband);
  cmd.velocity_m_s[2] = up >= 0.0F ? up * c.max_climb_m_s : up * c.max_descent_m_s;
  cmd.yaw_rate_rad_s = -deadbanded(p.yaw, c.stick_deadband) * c.max_yaw_rate_rad_s;
  return cmd;
}

// The RC link and the switches, judged each step (docs/pilot.md, "Arming", "RC loss").
class PilotLink {
 public:
  // Usable: valid, not the receiver's failsafe, and no older than rc_loss_timeout_s.
  void observe(bool have, const hal::PilotSample& p, std::uint64_t now_us, const PilotConfig& c) {
    const auto timeout_us = static_cast<std::uint64_t>(c.rc_loss_timeout_s * 1.0e6F + 0.5F);
    const std::uint64_t age_us = have && now_us > p.timestamp_us ? now_us - p.timestamp_us : 0;
    // A sample stamped after now (clock skew) counts as new, never as older than it is.
    usable_ = have && p.valid && !p.receiver_failsafe && age_us <= timeout_us;
    request_ = hal::ArmRequest::kNone;
    if (usable_) {
      sample_ = p;
      if (!seen_switch_) {
        seen_switch_ = true;  // a switch already at ARM when the link comes up does not arm
      } else if (p.arm_switch && !arm_switch_) {
        request_ = hal::ArmRequest::kArm;
      } else if (!p.arm_switch && arm_switch_) {
        request_ = hal::ArmRequest::kDisarm;
      }
      arm_switch_ = p.arm_switch;
      ever_usable_ = true;
    }
  }
  [[nodiscard]] bool usable() const { return usable_; }
  [[nodiscard]] bool ever_usable() const { return ever_usable_; }
  // The switch edge of this step: ARM (to be checked by the safety monitor) or DISARM.
  [[nodiscard]] hal::ArmRequest request() const { return request_; }
  // The last usable sample (what the sticks said).
  [[nodiscard]] const hal::PilotSample& sample() const { return sample_; }
  [[nodiscard]] bool throttle_low(const PilotConfig& c) const {
    return usable_ && sample_.throttle <= c.arm_max_throttle;
  }

 private:
  hal::PilotSample sample_{};
  bool usable_{false};
  bool ever_usable_{false};
  bool seen_switch_{false};
  bool arm_switch_{false};
  hal::ArmRequest request_{hal::ArmRequest::kNone};
};

// The land detector (docs/pilot.md, "Land detection"): true once its condition has held for the
// time of the rule in force, measured on the loop's clock.
class LandDetector {
 public:
  void reset() {
    since_us_ = 0;
    holding_ = false;
    climb_asked_ = false;
  }
  // descent_asked: the pilot holds the throttle down, or the RC-loss land is on.
  // climb_asked: anything but a descent was asked for this step (the throttle above its low
  // position, a mission, a hold).
  bool update(std::uint64_t now_us, bool descent_asked, bool climb_asked, float thrust_ratio, float vertical_speed_m_s,
              const PilotConfig& c) {
    climb_asked_ = climb_asked_ || climb_asked;
    const bool condition =
        descent_asked && thrust_ratio < c.land_max_thrust_ratio && std::fabs(vertical_speed_m_s) < c.land_max_speed_m_s;
    if (!condition) {
      holding_ = false;
      return false;
    }
    if (!holding_) {
      holding_ = true;
      since_us_ = now_us;
    }
    const float limit_s = climb_asked_ ? c.land_time_s : c.preflight_disarm_s;
    return static_cast<float>(now_us - since_us_) * 1.0e-6F >= limit_s;
  }
  [[nodiscard]] bool holding() const { return holding_; }

 private:
  std::uint64_t since_us_{0};
  bool holding_{false};
  bool climb_asked_{false};
};

}  // namespace windhover::app
