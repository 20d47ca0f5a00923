// ============================================================================================
//  CRITICAL FOR SAFETY. The one place that decides whether the motors may turn.
// ============================================================================================
// States: disarmed, armed, failsafe. Motors get rotor commands only while armed; in every other
// state the flight loop writes the safe command (esc_command below: all zero, armed = false).
//
//   disarmed --arm request, state fresh and valid, thrust demand low, throttle low--> armed
//   armed    --disarm request-->                                        disarmed
//   armed    --no fresh valid state for the stale limit (time), the latest state stale, or
//              invalid_limit rejected samples with no valid one between them--> failsafe (reason kept)
//   failsafe --disarm request-->                                        disarmed
// Failsafe is never left silently: only an explicit disarm leaves it, and arming again needs a
// new arm request. Disarming is always allowed. A refused arm request is counted with its reason.
//
// The rule that bounds a flight on bad input is in time, not in steps: whatever arrives instead
// (repeats, rejected samples, nothing), once no fresh valid state has come for longer than the
// stale limit the vehicle fails safe. A count of steps would depend on how many loop steps fall
// between two states; a loop faster than its state stream sees every bad sample followed by a
// repeat of it (docs/flight-loop.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/app/state_check.hpp"
#include "hal/arming_input.hpp"
#include "hal/esc_output.hpp"

namespace windhover::app {

enum class FlightMode : std::uint8_t { kDisarmed = 0, kArmed = 1, kFailsafe = 2 };

enum class FailsafeReason : std::uint8_t { kNone = 0, kStateStale = 1, kStateRejected = 2 };

enum class ArmRefusal : std::uint8_t {
  kNone = 0,
  kNoFreshState = 1,    // no sample, stale, or repeated
  kStateRejected = 2,   // not valid, not finite or out of range
  kThrustTooHigh = 3,   // the controller would start with more than the allowed thrust
  kInFailsafe = 4,      // disarm first
  kThrottleNotLow = 5,  // a pilot's throttle stick is not at its bottom (docs/pilot.md, "Arming")
};

[[nodiscard]] inline const char* to_string(FlightMode m) {
  switch (m) {
    case FlightMode::kDisarmed:
      return "disarmed";
    case FlightMode::kArmed:
      return "armed";
    case FlightMode::kFailsafe:
      return "failsafe";
  }
  return "?";
}

[[nodiscard]] inline const char* to_string(FailsafeReason r) {
  switch (r) {
    case FailsafeReason::kNone:
      return "none";
    case FailsafeReason::kStateStale:
      return "state stale";
    case FailsafeReason::kStateRejected:
      return "state rejected";
  }
  return "?";
}

[[nodiscard]] inline const char* to_string(ArmRefusal r) {
  switch (r) {
    case ArmRefusal::kNone:
      return "none";
    case ArmRefusal::kNoFreshState:
      return "no fresh state";
    case ArmRefusal::kStateRejected:
      return "state rejected";
    case ArmRefusal::kThrustTooHigh:
      return "thrust demand too high";
    case ArmRefusal::kInFailsafe:
      return "in failsafe";
    case ArmRefusal::kThrottleNotLow:
      return "throttle not low";
  }
  return "?";
}

struct SafetyConfig {
  // Rejected samples with no fresh valid one between them before failsafe. Repeats neither count
  // nor break the run, so each bad sample counts once however many steps see it. An earlier stop
  // than the time rule when the state stream is as fast as the loop; never a later one.
  std::uint32_t invalid_limit_steps{3};
  float arm_max_thrust_ratio{1.5F};  // thrust demand at arming <= this x weight
};

inline constexpr std::size_t kSampleCheckCount = static_cast<std::size_t>(SampleCheck::kOutOfRange) + 1U;
inline constexpr std::size_t kArmRefusalCount = static_cast<std::size_t>(ArmRefusal::kThrottleNotLow) + 1U;

struct SafetyCounters {
  std::uint64_t rejected_samples{0};  // stale, none, flagged invalid, not finite or out of range
  std::uint64_t repeated_samples{0};
  std::uint64_t arm_refusals{0};
  std::uint64_t failsafes{0};
  std::array<std::uint64_t, kSampleCheckCount> by_check{};  // steps per outcome of check_sample
  // Arm requests refused, per reason: a request held for many steps is refused at each, and the
  // last reason alone hides the others (a held sample refuses one step, a thrust check the next).
  std::array<std::uint64_t, kArmRefusalCount> refusals_by_reason{};

  [[nodiscard]] std::uint64_t count(SampleCheck c) const { return by_check[static_cast<std::size_t>(c)]; }
  [[nodiscard]] std::uint64_t count(ArmRefusal r) const { return refusals_by_reason[static_cast<std::size_t>(r)]; }
};

// What the loop tells the safety logic each step.
struct SafetyInput {
  hal::ArmRequest request{hal::ArmRequest::kNone};
  SampleCheck sample{SampleCheck::kNone};
  std::uint64_t now_us{0};          // the loop's clock at this step
  std::uint64_t sample_time_us{0};  // the sample's timestamp (read only when it is fresh)
  float thrust_demand_ratio{0.0F};  // thrust the controller would command now / weight (for arming)
  bool throttle_low{true};          // a pilot's throttle at its bottom (true where there is no pilot)
};

// What it decides.
struct SafetyDecision {
  FlightMode mode{FlightMode::kDisarmed};
  bool just_armed{false};  // reset the controller: estimates, integrators, observers
  bool fly{false};         // armed and the sample is fresh: run the controller on it
};

// The command the ESCs get this step: the controller's (flown or held) only while armed.
[[nodiscard]] inline hal::EscCommand esc_command(const SafetyDecision& d, const hal::EscCommand& controller) {
  return d.mode == FlightMode::kArmed ? controller : hal::EscCommand{};
}

[[nodiscard]] inline bool is_content_rejection(SampleCheck c) {
  return c == SampleCheck::kNotValid || c == SampleCheck::kNotFinite || c == SampleCheck::kOutOfRange;
}

class SafetyMonitor {
 public:
  // stale_limit_us: the longest an armed vehicle flies without a fresh valid state
  // (LoopConfig::stale_limit_us(), the same limit check_sample puts on a sample's age).
  explicit SafetyMonitor(const SafetyConfig& config = SafetyConfig{}, std::uint64_t stale_limit_us = 3000)
      : config_(config), stale_limit_us_(stale_limit_us) {}

  SafetyDecision update(const SafetyInput& in) {
    count(in.sample);
    note_sample(in);
    SafetyDecision d;
    apply_request(in, d);
    if (mode_ == FlightMode::kArmed) {
      const FailsafeReason reason = armed_failsafe_reason(in);
      if (reason != FailsafeReason::kNone) {
        mode_ = FlightMode::kFailsafe;
        failsafe_reason_ = reason;
        ++counters_.failsafes;
      }
    }
    d.mode = mode_;
    d.fly = mode_ == FlightMode::kArmed && in.sample == SampleCheck::kFresh;
    return d;
  }

  [[nodiscard]] FlightMode mode() const { return mode_; }
  [[nodiscard]] FailsafeReason failsafe_reason() const { return failsafe_reason_; }
  [[nodiscard]] ArmRefusal last_refusal() const { return last_refusal_; }
  [[nodiscard]] const SafetyCounters& counters() const { return counters_; }
  [[nodiscard]] const SafetyConfig& config() const { return config_; }
  [[nodiscard]] std::uint64_t stale_limit_us() const { return stale_limit_us_; }

 private:
  void count(SampleCheck c) {
    ++counters_.by_check[static_cast<std::size_t>(c)];
    if (is_rejection(c)) {
      ++counters_.rejected_samples;
    } else if (c == SampleCheck::kRepeat) {
      ++counters_.repeated_samples;
    }
  }

  // The time of the last fresh valid state, and what was rejected since. A sample stamped in the
  // future (clock skew on the source) counts from now, so that it cannot stretch the limit.
  void note_sample(const SafetyInput& in) {
    if (in.sample == SampleCheck::kFresh) {
      has_valid_ = true;
      last_valid_us_ = in.sample_time_us < in.now_us ? in.sample_time_us : in.now_us;
      rejected_since_valid_ = 0;
    } else if (is_content_rejection(in.sample)) {
      ++rejected_since_valid_;
    }
  }

  void apply_request(const SafetyInput& in, SafetyDecision& d) {
    if (in.request == hal::ArmRequest::kDisarm) {
      mode_ = FlightMode::kDisarmed;  // always allowed, from any state
      failsafe_reason_ = FailsafeReason::kNone;
    } else if (in.request == hal::ArmRequest::kArm) {
      last_refusal_ = arm_refusal(in);
      if (last_refusal_ != ArmRefusal::kNone) {
        ++counters_.arm_refusals;
        ++counters_.refusals_by_reason[static_cast<std::size_t>(last_refusal_)];
      } else if (mode_ == FlightMode::kDisarmed) {
        mode_ = FlightMode::kArmed;
        d.just_armed = true;
      }
    }
  }

  [[nodiscard]] ArmRefusal arm_refusal(const SafetyInput& in) const {
    if (mode_ == FlightMode::kFailsafe) {
      return ArmRefusal::kInFailsafe;
    }
    if (in.sample == SampleCheck::kNone || in.sample == SampleCheck::kStale || in.sample == SampleCheck::kRepeat) {
      return ArmRefusal::kNoFreshState;
    }
    if (in.sample != SampleCheck::kFresh) {
      return ArmRefusal::kStateRejected;
    }
    if (!in.throttle_low) {
      return ArmRefusal::kThrottleNotLow;
    }
    if (!(in.thrust_demand_ratio <= config_.arm_max_thrust_ratio)) {  // NaN refuses too
      return ArmRefusal::kThrustTooHigh;
    }
    return ArmRefusal::kNone;
  }

  // Armed only: kNone to keep flying. Arming needs a fresh valid sample, so has_valid_ holds here.
  [[nodiscard]] FailsafeReason armed_failsafe_reason(const SafetyInput& in) const {
    if (in.sample == SampleCheck::kStale || in.sample == SampleCheck::kNone) {
      return FailsafeReason::kStateStale;  // the newest sample is already past the limit
    }
    if (rejected_since_valid_ >= config_.invalid_limit_steps) {
      return FailsafeReason::kStateRejected;
    }
    const std::uint64_t since_valid_us = in.now_us > last_valid_us_ ? in.now_us - last_valid_us_ : 0;
    if (!has_valid_ || since_valid_us > stale_limit_us_) {
      // Named by what came instead of a valid state: bad samples, or nothing new.
      return rejected_since_valid_ > 0 ? FailsafeReason::kStateRejected : FailsafeReason::kStateStale;
    }
    return FailsafeReason::kNone;
  }

  SafetyConfig config_;
  std::uint64_t stale_limit_us_;
  FlightMode mode_{FlightMode::kDisarmed};
  FailsafeReason failsafe_reason_{FailsafeReason::kNone};
  ArmRefusal last_refusal_{ArmRefusal::kNone};
  bool has_valid_{false};
  std::uint64_t last_valid_us_{0};
  std::uint32_t rejected_since_valid_{0};
  SafetyCounters counters_{};
};

}  // namespace windhover::app
