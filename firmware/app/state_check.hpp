// Checks of a state sample before it may reach the controller: present, new, fresh, finite and
// in range. Part of the safety logic (safety.hpp): a sample that fails is counted and never fed on.
#pragma once

#include <cmath>
#include <cstdint>

#include "hal/state_input.hpp"

namespace windhover::app {

enum class SampleCheck : std::uint8_t {
  kFresh = 0,       // new, fresh and valid: fly on it
  kRepeat = 1,      // the same sample as last step, still fresh: hold the last command
  kNone = 2,        // the input never delivered a sample
  kStale = 3,       // older than the stale limit
  kNotValid = 4,    // the estimator flagged it invalid
  kNotFinite = 5,   // NaN or Inf in a field
  kOutOfRange = 6,  // angle, rate, position or speed beyond its limit
};

[[nodiscard]] inline const char* to_string(SampleCheck c) {
  switch (c) {
    case SampleCheck::kFresh:
      return "fresh";
    case SampleCheck::kRepeat:
      return "repeat";
    case SampleCheck::kNone:
      return "no state";
    case SampleCheck::kStale:
      return "stale state";
    case SampleCheck::kNotValid:
      return "state flagged invalid";
    case SampleCheck::kNotFinite:
      return "state not finite";
    case SampleCheck::kOutOfRange:
      return "state out of range";
  }
  return "?";
}

// Usable by the controller (fresh) or harmless to skip (repeat).
[[nodiscard]] inline bool is_rejection(SampleCheck c) { return c >= SampleCheck::kNone; }

struct StateLimits {
  float max_tilt_rad{1.4F};        // |roll|, |pitch| (80 deg; the Euler kinematics are singular at 90)
  float max_rate_rad_s{35.0F};     // |p|, |q|, |r| (2000 deg/s, a typical gyro range)
  float max_position_m{10000.0F};  // |x|, |y|, |z|
  float max_speed_m_s{60.0F};      // |vx|, |vy|, |vz|
  float max_rotor_speed_rad_s{5000.0F};
};

namespace detail {
template <std::size_t N>
[[nodiscard]] bool all_finite(const std::array<float, N>& v) {
  for (float x : v) {
    if (!std::isfinite(x)) {
      return false;
    }
  }
  return true;
}
template <std::size_t N>
[[nodiscard]] bool all_within(const std::array<float, N>& v, float limit, std::size_t count = N) {
  for (std::size_t i = 0; i < count; ++i) {
    if (std::fabs(v[i]) > limit) {
      return false;
    }
  }
  return true;
}
}  // namespace detail

// have: the input returned a sample at all; previous_sequence: the sequence of the last sample
// that was checked (has_previous false before the first).
[[nodiscard]] inline SampleCheck check_sample(bool have, const hal::StateSample& s, std::uint64_t now_us,
                                              std::uint64_t stale_limit_us, bool has_previous,
                                              std::uint32_t previous_sequence, const StateLimits& limits) {
  if (!have) {
    return SampleCheck::kNone;
  }
  // Age first: an old sample is stale whatever it holds. A sample stamped in the future (clock
  // skew on the source) counts as age 0.
  const std::uint64_t age_us = now_us > s.timestamp_us ? now_us - s.timestamp_us : 0;
  if (age_us > stale_limit_us) {
    return SampleCheck::kStale;
  }
  if (has_previous && s.sequence == previous_sequence) {
    return SampleCheck::kRepeat;
  }
  if (!s.valid) {
    return SampleCheck::kNotValid;
  }
  if (!detail::all_finite(s.attitude_rad) || !detail::all_finite(s.body_rate_rad_s) ||
      !detail::all_finite(s.position_m) || !detail::all_finite(s.velocity_m_s) ||
      (s.rotor_speed_valid && !detail::all_finite(s.rotor_speed_rad_s))) {
    return SampleCheck::kNotFinite;
  }
  if (!detail::all_within(s.attitude_rad, limits.max_tilt_rad, 2) ||
      !detail::all_within(s.body_rate_rad_s, limits.max_rate_rad_s) ||
      !detail::all_within(s.position_m, limits.max_position_m) ||
      !detail::all_within(s.velocity_m_s, limits.max_speed_m_s) ||
      (s.rotor_speed_valid && !detail::all_within(s.rotor_speed_rad_s, limits.max_rotor_speed_rad_s))) {
    return SampleCheck::kOutOfRange;
  }
  return SampleCheck::kFresh;
}

}  // namespace windhover::app
