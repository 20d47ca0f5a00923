// Configuration of the flight loop (rates, limits, safety), with one list of keys and ranges.
#pragma once

#include <cstdint>

#include "firmware/app/pilot.hpp"
#include "firmware/app/safety.hpp"
#include "firmware/app/setpoint_source.hpp"
#include "firmware/app/state_check.hpp"
#include "firmware/control/config_check.hpp"

namespace windhover::app {

struct LoopConfig {
  float rate_hz{1000.0F};           // fixed control rate, 100 Hz to 8 kHz
  float stale_limit_periods{3.0F};  // a state older than this many periods is stale
  SafetyConfig safety{};
  StateLimits limits{};
  // Where the mission source's origin is (setpoint_source.hpp). The mission itself is not
  // configuration: it is the loop's mission source (FlightLoop's MissionT).
  MissionFrame mission_frame{MissionFrame::kAbsolute};
  std::uint32_t telemetry_every_steps{10};  // one telemetry record every N steps (0: none)
  PilotConfig pilot{};  // enabled: fly what the pilot selects (docs/pilot.md); off: the mission source

  [[nodiscard]] std::uint64_t period_ns() const { return static_cast<std::uint64_t>(1.0e9F / rate_hz + 0.5F); }
  [[nodiscard]] std::uint64_t stale_limit_us() const {
    return static_cast<std::uint64_t>(stale_limit_periods * 1.0e6F / rate_hz + 0.5F);
  }
};

template <typename Config, typename F>
void for_each_loop_field(Config& c, F&& f) {
  f("rate_hz", c.rate_hz, 100.0, 8000.0);
  f("stale_limit_periods", c.stale_limit_periods, 1.0, 1000.0);
  f("safety.invalid_limit_steps", c.safety.invalid_limit_steps, 1.0, 1000.0);
  f("safety.arm_max_thrust_ratio", c.safety.arm_max_thrust_ratio, 0.0, 3.0);
  f("limits.max_tilt_rad", c.limits.max_tilt_rad, 0.1, 1.55);
  f("limits.max_rate_rad_s", c.limits.max_rate_rad_s, 1.0, 100.0);
  f("limits.max_position_m", c.limits.max_position_m, 1.0, 1e6);
  f("limits.max_speed_m_s", c.limits.max_speed_m_s, 0.1, 1000.0);
  f("limits.max_rotor_speed_rad_s", c.limits.max_rotor_speed_rad_s, 10.0, 1e5);
  f("telemetry_every_steps", c.telemetry_every_steps, 0.0, 1e6);
  for_each_pilot_field(c.pilot, f);
}

[[nodiscard]] inline control::ConfigIssue validate(const LoopConfig& config) {
  return control::check_fields(config, [](auto& c, auto&& f) { for_each_loop_field(c, f); });
}

}  // namespace windhover::app
