// The controller the in-process closed loop flies, behind one interface so that the comparison
// (windhover-compare) can put different controllers in the same loop. Host-side only: the virtual
// call costs a few ns per step here; the firmware calls its controller directly.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "firmware/control/cascade.hpp"

namespace windhover::sil {

class FlightController {
 public:
  FlightController() = default;
  FlightController(const FlightController&) = delete;
  FlightController& operator=(const FlightController&) = delete;
  FlightController(FlightController&&) = delete;
  FlightController& operator=(FlightController&&) = delete;
  virtual ~FlightController() = default;

  virtual void reset() = 0;
  // One control step; the output carries the mixer result and ESC commands (control::CascadeOutput).
  virtual const control::CascadeOutput& step(const control::VehicleState& state, const control::Setpoint& setpoint) = 0;
  // Observer estimates, sliding surfaces and adaptive gains where the controller has them (zero else).
  [[nodiscard]] virtual const control::CascadeStatus& status() const = 0;
};

// The paper's cascade (with whatever observer and adaptation options its config selects).
class CascadeController final : public FlightController {
 public:
  // Throws std::runtime_error naming the rejected key.
  CascadeController(const control::VehicleParams<float>& nominal, const control::ControllerConfig& config,
                    float rate_hz) {
    const control::ConfigIssue issue = cascade_.configure(nominal, config, rate_hz);
    if (!issue.ok()) {
      throw std::runtime_error(std::string("controller configuration: key '") + issue.key +
                               "' = " + std::to_string(issue.value) + " is outside [" + std::to_string(issue.min) +
                               ", " + std::to_string(issue.max) + "]" +
                               (issue.reason != nullptr ? std::string(": ") + issue.reason : ""));
    }
  }
  void reset() override { cascade_.reset(); }
  const control::CascadeOutput& step(const control::VehicleState& state, const control::Setpoint& sp) override {
    return cascade_.step(state, sp);
  }
  [[nodiscard]] const control::CascadeStatus& status() const override { return cascade_.status(); }
  [[nodiscard]] const control::Cascade& cascade() const { return cascade_; }

 private:
  control::Cascade cascade_;
};

}  // namespace windhover::sil
