// Comparison of a replayed control step's outputs with the recorded host outputs, and the
// tolerance the cross-target test accepts (docs/boards.md, "Equivalence tolerance").
//
// A value passes when |target - host| <= abs_floor + rel * |host|, per output group:
//   forces, torques, rotor speeds, throttle   rel = kRelTolerance, abs_floor = the group's floor
//   esc_raw (cascade and flight loop)         at most kEscRawToleranceCounts counts
//   saturation flags, the loop's armed flag   must be equal
// Why these numbers: both builds run the same single-precision source on IEEE-754 binary32
// hardware, with contraction off on both (x86-64 SSE2 has no FMA; the M7 is built with
// -ffp-contract=off), so the arithmetic itself rounds identically; what differs is libm (glibc's
// sinf/cosf/asinf/tanhf/sqrtf vs newlib's), at most a few ulp (a few 1e-7 relative) per call.
// Those differences enter the controller's integrators and adaptive estimates and are carried
// from step to step, but through stable filters (observers, command filters, bounded adaptation)
// that do not amplify them beyond the gain of the loop: 1e-4 relative leaves two orders of
// magnitude over what was measured (docs/boards.md) while a real miscompilation or a wrong ABI setting
// (double vs float, flush-to-zero, a dropped term) is off by far more. esc_raw is rounded to
// integers, so a difference far below one count can still flip one rounding: 1 count allowed.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "tests/boards/equivalence/stimulus_format.hpp"

namespace windhover::boards::equivalence {

inline constexpr float kRelTolerance = 1.0e-4F;
inline constexpr float kEscRawToleranceCounts = 1.0F;

// Absolute floor of each output (its units): a difference below it passes whatever the value.
// About 1e-4 of each quantity's typical scale on the Iris (torques ~0.1 N m, thrust ~15 N,
// rotor speeds ~800 rad/s, throttle ~0.6).
[[nodiscard]] inline float abs_floor(Output o) {
  switch (o) {
    case Output::kDemandRoll:
    case Output::kDemandPitch:
    case Output::kDemandYaw:
    case Output::kAchievedRoll:
    case Output::kAchievedPitch:
    case Output::kAchievedYaw:
      return 1.0e-5F;  // N m
    case Output::kDemandThrust:
    case Output::kAchievedThrust:
      return 1.0e-3F;  // N
    case Output::kRotorSpeed1:
    case Output::kRotorSpeed2:
    case Output::kRotorSpeed3:
    case Output::kRotorSpeed4:
      return 0.05F;  // rad/s
    case Output::kThrottle1:
    case Output::kThrottle2:
    case Output::kThrottle3:
    case Output::kThrottle4:
      return 5.0e-5F;
    default:
      return 0.0F;
  }
}

[[nodiscard]] inline bool is_esc_raw(Output o) {
  return (o >= Output::kEscRaw1 && o <= Output::kEscRaw4) || (o >= Output::kLoopEscRaw1 && o <= Output::kLoopEscRaw4);
}
[[nodiscard]] inline bool is_flag(Output o) {
  return (o >= Output::kSatRoll && o <= Output::kSatThrust) || o == Output::kLoopArmed;
}

[[nodiscard]] inline bool within_tolerance(Output o, float target, float host) {
  const float diff = std::fabs(target - host);
  if (is_flag(o)) {
    return target == host;
  }
  if (is_esc_raw(o)) {
    return diff <= kEscRawToleranceCounts;
  }
  return diff <= abs_floor(o) + kRelTolerance * std::fabs(host);
}

struct OutputStats {
  float max_abs_diff{0.0F};
  float max_rel_diff{0.0F};  // |diff| / |host| over the steps where |host| > abs floor
  std::uint32_t step_of_max_abs{0};
  std::uint32_t differing_steps{0};  // steps with any difference at all
  std::uint32_t failures{0};         // steps outside the tolerance
  std::uint32_t first_failure_step{0};
};

class Comparison {
 public:
  void add(std::uint32_t step, const OutputValues& target, const OutputValues& host) {
    for (std::size_t i = 0; i < kOutputFloats; ++i) {
      const auto o = static_cast<Output>(i);
      OutputStats& s = stats_[i];
      const float diff = std::fabs(target[i] - host[i]);
      const bool finite = std::isfinite(target[i]) && std::isfinite(host[i]);
      if (!finite || diff > 0.0F) {
        ++s.differing_steps;
      }
      if (diff > s.max_abs_diff) {
        s.max_abs_diff = diff;
        s.step_of_max_abs = step;
      }
      const float magnitude = std::fabs(host[i]);
      if (!is_flag(o) && magnitude > abs_floor(o) && magnitude > 0.0F) {
        s.max_rel_diff = std::max(s.max_rel_diff, diff / magnitude);
      }
      if (!finite || !within_tolerance(o, target[i], host[i])) {
        if (s.failures == 0U) {
          s.first_failure_step = step;
        }
        ++s.failures;
      }
    }
    ++steps_;
  }

  [[nodiscard]] const OutputStats& stats(Output o) const { return stats_[static_cast<std::size_t>(o)]; }
  [[nodiscard]] std::uint32_t steps() const { return steps_; }
  [[nodiscard]] std::uint32_t total_failures() const {
    std::uint32_t n = 0;
    for (const OutputStats& s : stats_) {
      n += s.failures;
    }
    return n;
  }
  [[nodiscard]] bool passed() const { return steps_ > 0U && total_failures() == 0U; }

 private:
  std::array<OutputStats, kOutputFloats> stats_{};
  std::uint32_t steps_{0};
};

}  // namespace windhover::boards::equivalence
