// Gains and options of the whole cascade, with one list of every key and its allowed range
// (for_each_controller_field) that the firmware validator and the SIL gain-file loader share.
//
// Defaults are the paper's published values (section "Simulation results"): b = 15,
// gamma_i = 20, lambda_1 = 20, lambda_x = lambda_y = 15, c_i = 15, rho_i = 20, eta_i = 5.0,
// epsilon = 0.01, h_i = 20, estimates starting at 0; with eta_i read as eta_hat(0) and epsilon as
// a saturation boundary layer (docs/equations.md section 6). Flyable sets override them from files.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/control/config_check.hpp"
#include "firmware/control/mixer.hpp"
#include "firmware/control/sliding_mode_channel.hpp"

namespace windhover::control {

// Channel order of the paper: F1 roll, F2 pitch, F3 yaw, F4 z, F5 x, F6 y.
enum Axis : std::uint8_t { kRoll = 0, kPitch = 1, kYaw = 2, kZ = 3, kX = 4, kY = 5 };
inline constexpr std::size_t kAxisCount = 6;
inline constexpr std::array<const char*, kAxisCount> kAxisNames{"roll", "pitch", "yaw", "z", "x", "y"};

struct ObserverConfig {
  bool enabled{true};  // false: estimates are still computed and reported but never compensated
  std::array<float, kAxisCount> gain_b{15.0F, 15.0F, 15.0F, 15.0F, 15.0F, 15.0F};  // the paper's b
};

struct ControllerConfig {
  std::array<ChannelGains, kAxisCount> channel{};
  ObserverConfig observer{};
  float tilt_max_rad{0.7F};                       // limit on the demanded tilt (about 40 deg)
  float attitude_filter_bandwidth_rad_s{200.0F};  // command filter of phi_d, theta_d
  float thrust_floor_ratio{0.2F};                 // U4 used as divisor in eq. 33 is at least this x m*g
  MixerPriority mixer_priority{MixerPriority::kAttitudeFirst};
  bool use_measured_rotor_speeds{true};  // observer input and Jr*Omega_r from ESC telemetry when valid
  bool ideal_actuators{false};           // U applied directly, no rotor limits (the paper's nominal setting)

  ControllerConfig() {
    // The paper: lambda_x = lambda_y = 15 (eq. 34); everything else shares the defaults above.
    channel[kX].rho = 15.0F;
    channel[kY].rho = 15.0F;
  }
};

// Names of the choices, in the order of their enum values.
inline constexpr std::array<const char*, 3> kSwitchingNames{"sgn", "sat", "tanh"};
inline constexpr std::array<const char*, 2> kMixerPriorityNames{"attitude_first", "thrust_first"};

namespace detail {

// Builds "prefix.name" in a fixed buffer so that visitors get dotted keys without allocating.
class KeyBuffer {
 public:
  const char* join(const char* prefix, const char* name) {
    std::size_t n = 0;
    for (const char* p = prefix; *p != '\0' && n + 1 < kSize; ++p) {
      buf_[n++] = *p;
    }
    if (n + 1 < kSize) {
      buf_[n++] = '.';
    }
    for (const char* p = name; *p != '\0' && n + 1 < kSize; ++p) {
      buf_[n++] = *p;
    }
    buf_[n] = '\0';
    return buf_.data();
  }

 private:
  static constexpr std::size_t kSize = 64;
  std::array<char, kSize> buf_{};
};

}  // namespace detail

// Calls, for every field of the config:
//   f(key, float& field, min, max)           numbers
//   f(key, Enum& field, names)               choices, names as std::array<const char*, N>
//   f(key, bool& field)                      flags
// Keys are dotted paths ("roll.c1", "observer.b.z", "tilt_max_rad"), valid during the call only.
template <typename Config, typename F>
void for_each_controller_field(Config& c, F&& f) {
  detail::KeyBuffer key;
  detail::KeyBuffer sub;
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    const char* axis = kAxisNames[i];
    auto& g = c.channel[i];
    f(key.join(axis, "c1"), g.c1, 0.0, 1e4);
    f(key.join(axis, "c2"), g.c2, 0.0, 1e6);
    f(key.join(axis, "h"), g.h, 0.0, 1e4);
    f(key.join(axis, "rho"), g.rho, 0.0, 1e4);
    f(key.join(axis, "gamma"), g.gamma, 0.0, 1e4);
    f(key.join(axis, "eta0"), g.eta0, 0.0, 1e4);
    f(key.join(axis, "theta0_ratio"), g.theta0_ratio, 0.0, 10.0);
    f(key.join(axis, "epsilon"), g.epsilon, 1e-6, 1e3);
    f(key.join(axis, "integral_limit"), g.integral_limit, 0.0, 1e6);
    f(key.join(axis, "switching"), g.switching, kSwitchingNames);
    const char* adapt = sub.join(axis, "adaptation");
    f(key.join(adapt, "dead_zone"), g.adaptation.dead_zone, 0.0, 1e3);
    f(key.join(adapt, "projection"), g.adaptation.projection);
    f(key.join(adapt, "theta_min_ratio"), g.adaptation.theta_min_ratio, 0.0, 10.0);
    f(key.join(adapt, "theta_max_ratio"), g.adaptation.theta_max_ratio, 0.0, 100.0);
    f(key.join(adapt, "eta_min"), g.adaptation.eta_min, 0.0, 1e4);
    f(key.join(adapt, "eta_max"), g.adaptation.eta_max, 0.0, 1e5);
    f(key.join(adapt, "leakage_per_s"), g.adaptation.leakage_per_s, 0.0, 1e3);
  }
  f("observer.enabled", c.observer.enabled);
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    f(key.join("observer.b", kAxisNames[i]), c.observer.gain_b[i], 0.0, 1e4);
  }
  f("tilt_max_rad", c.tilt_max_rad, 0.05, 1.4);
  f("attitude_filter_bandwidth_rad_s", c.attitude_filter_bandwidth_rad_s, 0.1, 1e5);
  f("thrust_floor_ratio", c.thrust_floor_ratio, 0.01, 1.0);
  f("mixer_priority", c.mixer_priority, kMixerPriorityNames);
  f("use_measured_rotor_speeds", c.use_measured_rotor_speeds);
  f("ideal_actuators", c.ideal_actuators);
}

// Range checks over every numeric field, then the relations between fields.
[[nodiscard]] inline ConfigIssue validate(const ControllerConfig& config) {
  ConfigIssue issue = check_fields(config, [](auto& c, auto&& f) { for_each_controller_field(c, f); });
  if (!issue.ok()) {
    return issue;
  }
  detail::KeyBuffer key;
  detail::KeyBuffer sub;
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    const AdaptationConfig& a = config.channel[i].adaptation;
    const char* adapt = sub.join(kAxisNames[i], "adaptation");
    if (a.theta_min_ratio > a.theta_max_ratio) {
      return ConfigIssue::make(key.join(adapt, "theta_min_ratio"), static_cast<double>(a.theta_min_ratio), 0.0,
                               static_cast<double>(a.theta_max_ratio), "must not exceed theta_max_ratio");
    }
    if (a.eta_min > a.eta_max) {
      return ConfigIssue::make(key.join(adapt, "eta_min"), static_cast<double>(a.eta_min), 0.0,
                               static_cast<double>(a.eta_max), "must not exceed eta_max");
    }
  }
  return ConfigIssue{};
}

}  // namespace windhover::control
