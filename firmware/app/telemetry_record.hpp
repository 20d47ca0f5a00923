// What the flight loop publishes to the telemetry sink: mode, safety counters, timing, state and
// the last command. Plain data, fixed size.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/app/safety.hpp"
#include "firmware/app/state_check.hpp"

namespace windhover::app {

struct TelemetryRecord {
  std::uint64_t time_us{0};
  std::uint64_t step{0};
  FlightMode mode{FlightMode::kDisarmed};
  FailsafeReason failsafe_reason{FailsafeReason::kNone};
  ArmRefusal last_refusal{ArmRefusal::kNone};
  SampleCheck last_sample{SampleCheck::kNone};
  SafetyCounters safety{};
  std::uint64_t overruns{0};
  std::uint64_t rate_violations{0};
  std::uint64_t dt_guard_trips{0};
  std::uint64_t exec_max_ns{0};
  std::uint64_t period_error_max_ns{0};
  std::array<float, 3> position_m{};
  std::array<float, 3> attitude_rad{};
  std::array<std::int16_t, 4> esc_raw{};
  std::array<float, 6> disturbance_estimate{};
  float thrust_demand_N{0.0F};
};

}  // namespace windhover::app
