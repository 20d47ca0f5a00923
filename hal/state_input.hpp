// HAL contract: the latest vehicle state estimate with its time and validity. The flight code
// checks it (age, sequence, finite and in range) before it reaches the controller.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>

namespace windhover::hal {

struct StateSample {
  std::uint64_t timestamp_us{0};             // when the estimate was valid, on this board's monotonic clock
  std::uint32_t sequence{0};                 // increments with every new estimate
  bool valid{false};                         // the estimator's own flag
  std::array<float, 3> attitude_rad{};       // roll, pitch, yaw (Z-Y-X Euler)
  std::array<float, 3> body_rate_rad_s{};    // p, q, r
  std::array<float, 3> position_m{};         // world, z up
  std::array<float, 3> velocity_m_s{};       // world
  std::array<float, 4> rotor_speed_rad_s{};  // from ESC telemetry
  bool rotor_speed_valid{false};
};

// latest(out): copies the newest sample into out; false while there has never been one.
template <typename S>
concept StateInput = requires(S& input, StateSample& out) {
  { input.latest(out) } -> std::same_as<bool>;
};

}  // namespace windhover::hal
