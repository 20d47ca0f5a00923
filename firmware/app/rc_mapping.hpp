// From a receiver's RC channels (dronecan.sensors.rc.RCInput, microseconds) to the pilot input of
// hal/pilot_input.hpp: which channel is which, and each channel's min/centre/max, as one config
// struct with one list of keys and ranges (for_each_rc_field: the parameters of later; the
// project's pattern, loop_config.hpp). docs/pilot.md, "Channel mapping".
#pragma once

#include <cstdint>

#include "firmware/control/config_check.hpp"
#include "firmware/protocol/messages/rc_input.hpp"
#include "hal/pilot_input.hpp"

namespace windhover::app {

struct RcChannel {
  std::uint8_t channel{1};  // 1-based index into RCInput.rcin
  float min_us{1000.0F};
  float centre_us{1500.0F};
  float max_us{2000.0F};
  bool reversed{false};  // max_us means stick left/back/down (or switch low)
};

// Defaults: AETR on channels 1-4 (ArduPilot's RCMAP_ROLL/PITCH/THROTTLE/YAW = 1/2/3/4), the arm
// switch on 5, the mode switch on 6; 1000/1500/2000 us. Pitch forward is max_us: set
// pitch.reversed for a transmitter that sends less for forward (ArduPilot's convention).
struct RcMapping {
  RcChannel roll{1};
  RcChannel pitch{2};
  RcChannel throttle{3};
  RcChannel yaw{4};
  RcChannel arm{5};
  RcChannel mode{6};
  // A channel outside this window is not a pilot's stick: the sample is invalid (a receiver that
  // sends 0 or 4095 for "no signal", a broken wire).
  float valid_min_us{800.0F};
  float valid_max_us{2200.0F};
};

template <typename Map, typename F>
void for_each_rc_channel_field(const char* prefix_channel, const char* prefix_min, const char* prefix_centre,
                               const char* prefix_max, const char* prefix_reversed, Map& c, F&& f) {
  f(prefix_channel, c.channel, 1.0, 32.0);
  f(prefix_min, c.min_us, 800.0, 2200.0);
  f(prefix_centre, c.centre_us, 800.0, 2200.0);
  f(prefix_max, c.max_us, 800.0, 2200.0);
  f(prefix_reversed, c.reversed);
}

template <typename Config, typename F>
void for_each_rc_field(Config& c, F&& f) {
  for_each_rc_channel_field("rc.roll.channel", "rc.roll.min_us", "rc.roll.centre_us", "rc.roll.max_us",
                            "rc.roll.reversed", c.roll, f);
  for_each_rc_channel_field("rc.pitch.channel", "rc.pitch.min_us", "rc.pitch.centre_us", "rc.pitch.max_us",
                            "rc.pitch.reversed", c.pitch, f);
  for_each_rc_channel_field("rc.throttle.channel", "rc.throttle.min_us", "rc.throttle.centre_us", "rc.throttle.max_us",
                            "rc.throttle.reversed", c.throttle, f);
  for_each_rc_channel_field("rc.yaw.channel", "rc.yaw.min_us", "rc.yaw.centre_us", "rc.yaw.max_us", "rc.yaw.reversed",
                            c.yaw, f);
  for_each_rc_channel_field("rc.arm.channel", "rc.arm.min_us", "rc.arm.centre_us", "rc.arm.max_us", "rc.arm.reversed",
                            c.arm, f);
  for_each_rc_channel_field("rc.mode.channel", "rc.mode.min_us", "rc.mode.centre_us", "rc.mode.max_us",
                            "rc.mode.reversed", c.mode, f);
  f("rc.valid_min_us", c.valid_min_us, 0.0, 4095.0);
  f("rc.valid_max_us", c.valid_max_us, 0.0, 4095.0);
}

namespace detail {

[[nodiscard]] inline control::ConfigIssue check_channel(const char* key, const RcChannel& c, const RcMapping& m) {
  if (!(c.min_us < c.centre_us && c.centre_us < c.max_us)) {
    return control::ConfigIssue::make(key, static_cast<double>(c.centre_us), static_cast<double>(c.min_us),
                                      static_cast<double>(c.max_us), "needs min_us < centre_us < max_us");
  }
  if (c.min_us < m.valid_min_us || c.max_us > m.valid_max_us) {
    return control::ConfigIssue::make(key, static_cast<double>(c.min_us), static_cast<double>(m.valid_min_us),
                                      static_cast<double>(m.valid_max_us),
                                      "min_us and max_us must lie inside rc.valid_min_us .. rc.valid_max_us");
  }
  return {};
}

}  // namespace detail

// Ranges, then the cross-field rules: min < centre < max inside the valid window, and six
// different channels.
[[nodiscard]] inline control::ConfigIssue validate(const RcMapping& m) {
  control::ConfigIssue issue = control::check_fields(m, [](auto& c, auto&& f) { for_each_rc_field(c, f); });
  if (!issue.ok()) {
    return issue;
  }
  const RcChannel* all[] = {&m.roll, &m.pitch, &m.throttle, &m.yaw, &m.arm, &m.mode};
  const char* keys[] = {"rc.roll.centre_us", "rc.pitch.centre_us", "rc.throttle.centre_us",
                        "rc.yaw.centre_us",  "rc.arm.centre_us",   "rc.mode.centre_us"};
  const char* channel_keys[] = {"rc.roll.channel", "rc.pitch.channel", "rc.throttle.channel",
                                "rc.yaw.channel",  "rc.arm.channel",   "rc.mode.channel"};
  for (int i = 0; i < 6; ++i) {
    issue = detail::check_channel(keys[i], *all[i], m);
    if (!issue.ok()) {
      return issue;
    }
    for (int j = 0; j < i; ++j) {
      if (all[i]->channel == all[j]->channel) {
        return control::ConfigIssue::make(channel_keys[i], all[i]->channel, 1.0, 32.0,
                                          "each function needs a channel of its own");
      }
    }
  }
  return {};
}

// A stick's value in [-1, 1]: 0 at centre_us, +-1 at max_us/min_us (each side scaled on its own,
// so an off-centre trim still reaches both ends), clamped.
[[nodiscard]] inline float normalised_stick(float us, const RcChannel& c) {
  float v =
      us >= c.centre_us ? (us - c.centre_us) / (c.max_us - c.centre_us) : (us - c.centre_us) / (c.centre_us - c.min_us);
  v = v > 1.0F ? 1.0F : (v < -1.0F ? -1.0F : v);
  return c.reversed ? -v : v;
}

// Throttle in [0, 1]: 0 at min_us, 1 at max_us (centre_us is not used: throttle is linear).
[[nodiscard]] inline float normalised_throttle(float us, const RcChannel& c) {
  float v = (us - c.min_us) / (c.max_us - c.min_us);
  v = v > 1.0F ? 1.0F : (v < 0.0F ? 0.0F : v);
  return c.reversed ? 1.0F - v : v;
}

// The pilot sample of one RCInput. Switches: ARM above halfway from centre to max (1750 us with the
// defaults); mode low below a third of the way from centre to min, high beyond a third towards max.
[[nodiscard]] inline hal::PilotSample pilot_sample_from(const dronecan::RcInput& m, const RcMapping& map,
                                                        std::uint64_t time_us, std::uint32_t sequence) {
  hal::PilotSample s;
  s.timestamp_us = time_us;
  s.sequence = sequence;
  s.receiver_failsafe = m.failsafe();
  bool present = true;
  auto value = [&](const RcChannel& c) {
    const std::size_t i = static_cast<std::size_t>(c.channel) - 1U;
    if (i >= m.rcin.size()) {
      present = false;
      return c.centre_us;
    }
    const float us = static_cast<float>(m.rcin[i]);
    present = present && us >= map.valid_min_us && us <= map.valid_max_us;
    return us;
  };
  s.roll = normalised_stick(value(map.roll), map.roll);
  s.pitch = normalised_stick(value(map.pitch), map.pitch);
  s.yaw = normalised_stick(value(map.yaw), map.yaw);
  s.throttle = normalised_throttle(value(map.throttle), map.throttle);
  s.arm_switch = normalised_stick(value(map.arm), map.arm) > 0.5F;
  const float mode = normalised_stick(value(map.mode), map.mode);
  s.mode_switch = mode < -1.0F / 3.0F ? 0U : (mode > 1.0F / 3.0F ? 2U : 1U);
  s.valid = present;
  return s;
}

}  // namespace windhover::app
