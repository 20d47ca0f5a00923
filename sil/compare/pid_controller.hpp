// control::PidCascade behind sil::FlightController, so that the closed loop flies it like the
// paper's cascade. The PID has no observer and no switching gains: its CascadeStatus reports zero
// estimates and gains (windhover-compare writes them as "nan", not as zero), and as the attitude
// reference the Euler angles of its attitude setpoint (which closed_loop measures the roll and
// pitch errors against, as it does against the cascade's filtered references).
#pragma once

#include <stdexcept>
#include <string>

#include "firmware/control/euler_kinematics.hpp"
#include "firmware/control/pid_cascade.hpp"
#include "sil/sim/flight_controller.hpp"

namespace windhover::sil {

class PidController final : public FlightController {
 public:
  // Throws std::runtime_error naming the rejected key.
  PidController(const control::VehicleParams<float>& nominal, const control::PidConfig& config, float rate_hz) {
    const control::ConfigIssue issue = pid_.configure(nominal, config, rate_hz);
    if (!issue.ok()) {
      throw std::runtime_error(std::string("PID configuration: key '") + issue.key +
                               "' = " + std::to_string(issue.value) + " is outside [" + std::to_string(issue.min) +
                               ", " + std::to_string(issue.max) + "]" +
                               (issue.reason != nullptr ? std::string(": ") + issue.reason : ""));
    }
  }

  void reset() override {
    pid_.reset();
    status_ = control::CascadeStatus{};
  }

  const control::CascadeOutput& step(const control::VehicleState& state, const control::Setpoint& sp) override {
    const control::CascadeOutput& out = pid_.step(state, sp);
    const control::PidStatus& s = pid_.status();
    status_.attitude_ref_rad = control::Vec3f(s.attitude_setpoint_rad(0), s.attitude_setpoint_rad(1), sp.yaw.pos);
    status_.euler_rate_rad_s = control::euler_rates_from_body_rates(state.attitude_rad, state.body_rate_rad_s);
    status_.tilt_limited = s.tilt_limited;
    status_.applied_last_period = out.mixer.achieved;
    return out;
  }

  [[nodiscard]] const control::CascadeStatus& status() const override { return status_; }
  [[nodiscard]] const control::PidCascade& pid() const { return pid_; }

 private:
  control::PidCascade pid_;
  control::CascadeStatus status_;
};

}  // namespace windhover::sil
