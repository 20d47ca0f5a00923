// Every sequence of safety inputs up to a depth, not examples: each step is one of 8 sample kinds
// x 3 arm requests x 2 arrival gaps (48 inputs), and the properties below must hold after every
// step of every sequence. The depth is WINDHOVER_SAFETY_DEPTH from the environment, else the
// compile definition WINDHOVER_SAFETY_EXHAUSTIVE_DEPTH (tests/app/CMakeLists.txt: smaller under
// the sanitizers), else 5.
//
// Properties (firmware/app/safety.hpp):
//   1. armed only after an arm request with a fresh valid state, from disarmed;
//   2. armed only while the last fresh valid state is at most the stale limit old, and from armed
//      the first step past it is failsafe (unless it disarms): failsafe within the limit;
//   3. failsafe is left only by a disarm request, to disarmed;
//   4. every non-armed step gives the motors the safe command and does not fly;
//   5. a failsafe reason is set exactly while in failsafe.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "firmware/app/safety.hpp"

#ifndef WINDHOVER_SAFETY_EXHAUSTIVE_DEPTH
#define WINDHOVER_SAFETY_EXHAUSTIVE_DEPTH 5
#endif

namespace windhover::app {
namespace {

constexpr std::uint64_t kLimitUs = 3000;  // 3 periods of a 1 kHz loop
constexpr float kLowThrust = 0.5F;

// A fresh sample is either new (taken now) or as old as the limit allows (aged).
struct Kind {
  SampleCheck check;
  std::uint64_t age_us;
};
constexpr std::array<Kind, 8> kKinds{{{SampleCheck::kFresh, 0},
                                      {SampleCheck::kFresh, kLimitUs},
                                      {SampleCheck::kRepeat, 0},
                                      {SampleCheck::kNone, 0},
                                      {SampleCheck::kStale, 0},
                                      {SampleCheck::kNotValid, 0},
                                      {SampleCheck::kNotFinite, 0},
                                      {SampleCheck::kOutOfRange, 0}}};
constexpr std::array<hal::ArmRequest, 3> kRequests{hal::ArmRequest::kNone, hal::ArmRequest::kArm,
                                                   hal::ArmRequest::kDisarm};
// Time since the previous step: one loop period, or just past the whole limit at once (a stall).
constexpr std::array<std::uint64_t, 2> kGapsUs{1000, kLimitUs + 1};
constexpr std::uint64_t kInputs = kKinds.size() * kRequests.size() * kGapsUs.size();

// What the properties need to know of the path so far, kept by the checker itself.
struct Path {
  SafetyMonitor monitor{SafetyConfig{}, kLimitUs};
  std::uint64_t now_us{1'000'000};
  bool has_valid{false};
  std::uint64_t last_valid_us{0};
};

struct Search {
  int depth;
  std::uint64_t steps{0};
  std::uint64_t sequences{0};
  std::uint64_t failures{0};

  void fail(const char* what, int level) {
    if (++failures <= 5) {
      ADD_FAILURE() << what << " at step " << level + 1;
    }
  }

  void check(const Path& before, const Path& after, const SafetyInput& in, const SafetyDecision& d, int level) {
    const FlightMode was = before.monitor.mode();
    const FlightMode now = d.mode;
    const bool fresh = in.sample == SampleCheck::kFresh;
    const bool disarm = in.request == hal::ArmRequest::kDisarm;
    if (now == FlightMode::kArmed && was != FlightMode::kArmed &&
        !(in.request == hal::ArmRequest::kArm && fresh && was == FlightMode::kDisarmed)) {
      fail("armed without an arm request and a fresh valid state", level);
    }
    if (d.just_armed != (now == FlightMode::kArmed && was != FlightMode::kArmed)) {
      fail("just_armed not on the arming step", level);
    }
    const bool past_limit = !after.has_valid || after.now_us - after.last_valid_us > kLimitUs;
    if (now == FlightMode::kArmed && past_limit) {
      fail("armed with no fresh valid state for longer than the stale limit", level);
    }
    if (was == FlightMode::kArmed && past_limit && !disarm && now != FlightMode::kFailsafe) {
      fail("past the stale limit from armed without failsafe", level);
    }
    if (was == FlightMode::kArmed && now == FlightMode::kDisarmed && !disarm) {
      fail("disarmed without a disarm request", level);
    }
    if (was == FlightMode::kFailsafe && now != FlightMode::kFailsafe && !(disarm && now == FlightMode::kDisarmed)) {
      fail("failsafe left other than by disarm", level);
    }
    const hal::EscCommand flying{{4000, 4000, 4000, 4000}, true};
    const hal::EscCommand out = esc_command(d, flying);
    if (now != FlightMode::kArmed && (out.armed || out.raw != hal::EscCommand{}.raw || d.fly)) {
      fail("motors not at the safe command in a non-armed step", level);
    }
    if (d.fly && !(now == FlightMode::kArmed && fresh)) {
      fail("flew without being armed on a fresh sample", level);
    }
    if ((after.monitor.failsafe_reason() != FailsafeReason::kNone) != (now == FlightMode::kFailsafe)) {
      fail("failsafe reason not set exactly in failsafe", level);
    }
  }

  void explore(const Path& path, int level) {
    if (level == depth) {
      ++sequences;
      return;
    }
    for (const Kind& kind : kKinds) {
      for (hal::ArmRequest request : kRequests) {
        for (std::uint64_t gap : kGapsUs) {
          Path next = path;
          next.now_us += gap;
          SafetyInput in;
          in.request = request;
          in.sample = kind.check;
          in.now_us = next.now_us;
          in.sample_time_us = next.now_us - kind.age_us;
          in.thrust_demand_ratio = kLowThrust;
          if (kind.check == SampleCheck::kFresh) {
            next.has_valid = true;
            next.last_valid_us = in.sample_time_us;
          }
          const SafetyDecision d = next.monitor.update(in);
          ++steps;
          check(path, next, in, d, level);
          explore(next, level + 1);
        }
      }
    }
  }
};

int configured_depth() {
  if (const char* env = std::getenv("WINDHOVER_SAFETY_DEPTH"); env != nullptr && *env != '\0') {
    return std::atoi(env);
  }
  return WINDHOVER_SAFETY_EXHAUSTIVE_DEPTH;
}

TEST(SafetyExhaustive, EverySequenceUpToTheDepthKeepsTheProperties) {
  const int depth = configured_depth();
  ASSERT_GE(depth, 1);
  ASSERT_LE(depth, 7);
  Search search{depth};
  const auto t0 = std::chrono::steady_clock::now();
  search.explore(Path{}, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::uint64_t expected = 1;
  for (int i = 0; i < depth; ++i) {
    expected *= kInputs;
  }
  EXPECT_EQ(search.sequences, expected);
  EXPECT_EQ(search.failures, 0U);
  std::printf("safety exhaustive: depth %d, %llu inputs per step, %llu sequences, %llu steps checked, %.1f s\n", depth,
              static_cast<unsigned long long>(kInputs), static_cast<unsigned long long>(search.sequences),
              static_cast<unsigned long long>(search.steps), seconds);
}

}  // namespace
}  // namespace windhover::app
