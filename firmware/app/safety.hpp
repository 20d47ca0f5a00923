// ============================================================================================
//  CRITICAL FOR SAFETY. The one place that decides whether the motors may turn.
// ============================================================================================
// States: disarmed, armed, failsafe. Motors get rotor commands only while armed; in every other
// state the flight loop writes the safe command (all zero, armed = false).
//
//   disarmed --arm request, state fresh and valid, thrust demand low--> armed
//   armed    --disarm request-->                                        disarmed
//   armed    --state stale, or rejected for invalid_limit steps in a row--> failsafe (reason kept)
//   failsafe --disarm request-->                                        disarmed
// Failsafe is never left silently: only an explicit disarm leaves it, and arming again needs a
// new arm request. Disarming is always allowed. A refused arm request is counted with its reason.
#pragma once

#include <cstdint>

#include "firmware/app/state_check.hpp"
#include "hal/arming_input.hpp"

namespace windhover::app {

enum class FlightMode : std::uint8_t { kDisarmed = 0, kArmed = 1, kFailsafe = 2 };

enum class FailsafeReason : std::uint8_t { kNone = 0, kStateStale = 1, kStateRejected = 2 };

enum class ArmRefusal : std::uint8_t {
  kNone = 0,
  kNoFreshState = 1,     // no sample, stale, or repeated
  kStateRejected = 2,    // not valid, not finite or out of range
  kThrustTooHigh = 3,    // the controller would start with more than the allowed thrust
  kInFailsafe = 4,       // disarm first
};

[[nodiscard]] inline const char* to_string(FlightMode m) {
  switch (m) {
    case FlightMode::kDisarmed: return "disarmed";
    case FlightMode::kArmed: return "armed";
    case FlightMode::kFailsafe: return "failsafe";
  }
  return "?";
}

[[nodiscard]] inline const char* to_string(FailsafeReason r) {
  switch (r) {
    case FailsafeReason::kNone: return "none";
    case FailsafeReason::kStateStale: return "state stale";
    case FailsafeReason::kStateRejected: return "state rejected";
  }
  return "?";
}

[[nodiscard]] inline const char* to_string(ArmRefusal r) {
  switch (r) {
    case ArmRefusal::kNone: return "none";
    case ArmRefusal::kNoFreshState: return "no fresh state";
    case ArmRefusal::kStateRejected: return "state rejected";
    case ArmRefusal::kThrustTooHigh: return "thrust demand too high";
    case ArmRefusal::kInFailsafe: return "in failsafe";
  }
  return "?";
}

struct SafetyConfig {
  std::uint32_t invalid_limit_steps{3};  // consecutive rejected samples (not stale) before failsafe
  float arm_max_thrust_ratio{1.5F};      // thrust demand at arming <= this x weight
};

struct SafetyCounters {
  std::uint64_t rejected_samples{0};  // stale, flagged invalid, not finite or out of range
  std::uint64_t repeated_samples{0};
  std::uint64_t arm_refusals{0};
  std::uint64_t failsafes{0};
};

// What the loop tells the safety logic each step.
struct SafetyInput {
  hal::ArmRequest request{hal::ArmRequest::kNone};
  SampleCheck sample{SampleCheck::kNone};
  float thrust_demand_ratio{0.0F};  // thrust the controller would command now / weight (for arming)
};

// What it decides.
struct SafetyDecision {
  FlightMode mode{FlightMode::kDisarmed};
  bool just_armed{false};  // reset the controller: estimates, integrators, observers
  bool fly{false};         // armed and the sample is fresh: run the controller on it
};

class SafetyMonitor {
 public:
  explicit SafetyMonitor(const SafetyConfig& config = SafetyConfig{}) : config_(config) {}

  SafetyDecision update(const SafetyInput& in) {
    SafetyDecision d;
    const bool rejected = is_rejection(in.sample);
    if (rejected) {
      ++counters_.rejected_samples;
      ++consecutive_rejected_;
    } else {
      consecutive_rejected_ = 0;
      if (in.sample == SampleCheck::kRepeat) {
        ++counters_.repeated_samples;
      }
    }

    if (in.request == hal::ArmRequest::kDisarm) {
      mode_ = FlightMode::kDisarmed;  // always allowed, from any state
      failsafe_reason_ = FailsafeReason::kNone;
    } else if (in.request == hal::ArmRequest::kArm) {
      last_refusal_ = arm_refusal(in);
      if (last_refusal_ == ArmRefusal::kNone) {
        if (mode_ == FlightMode::kDisarmed) {
          mode_ = FlightMode::kArmed;
          d.just_armed = true;
          consecutive_rejected_ = 0;
        }
      } else {
        ++counters_.arm_refusals;
      }
    }

    if (mode_ == FlightMode::kArmed) {
      FailsafeReason reason = FailsafeReason::kNone;
      if (in.sample == SampleCheck::kStale || in.sample == SampleCheck::kNone) {
        reason = FailsafeReason::kStateStale;  // the age limit already is the time limit
      } else if (rejected && consecutive_rejected_ >= config_.invalid_limit_steps) {
        reason = FailsafeReason::kStateRejected;
      }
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

 private:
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
    if (!(in.thrust_demand_ratio <= config_.arm_max_thrust_ratio)) {  // NaN refuses too
      return ArmRefusal::kThrustTooHigh;
    }
    return ArmRefusal::kNone;
  }

  SafetyConfig config_;
  FlightMode mode_{FlightMode::kDisarmed};
  FailsafeReason failsafe_reason_{FailsafeReason::kNone};
  ArmRefusal last_refusal_{ArmRefusal::kNone};
  std::uint32_t consecutive_rejected_{0};
  SafetyCounters counters_{};
};

}  // namespace windhover::app
