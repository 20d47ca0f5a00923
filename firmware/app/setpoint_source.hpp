// The setpoint contract: what the flight loop asks each flown step for the setpoint it flies
// (docs/pilot.md, "Modes and the setpoint contract"). Two implementations: the mission player (a
// compiled-in mission of mission.hpp as a function of the time since it started) and the
// stick-driven hold (a point that velocity commands move, the position/altitude hold mode and
// the RC-loss land and hold). No allocation, no virtual calls: the loop owns one of each.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>

#include "firmware/app/mission.hpp"
#include "firmware/control/euler_kinematics.hpp"
#include "firmware/control/types.hpp"

namespace windhover::app {

// What a source is told each flown step.
struct SetpointTick {
  float t_s{0.0F};   // time since the source was started (steps since then x dt: judged by time)
  float dt_s{0.0F};  // the loop's period
  std::array<float, 3> velocity_m_s{};  // commanded velocity, world frame (the hold only)
  float yaw_rate_rad_s{0.0F};           // commanded yaw rate (the hold only)
};

template <typename S>
concept SetpointSource = requires(S& source, const SetpointTick& tick) {
  { source.next(tick) } -> std::same_as<control::Setpoint>;
};

// A mission from the time it started, its origin offset_m from the mission's own (mission.hpp).
class MissionPlayer {
 public:
  void start(Mission mission, const std::array<float, 3>& offset_m) {
    mission_ = mission;
    offset_m_ = offset_m;
  }
  [[nodiscard]] control::Setpoint next(const SetpointTick& tick) const {
    return shifted(mission_setpoint(mission_, tick.t_s), offset_m_);
  }
  [[nodiscard]] const std::array<float, 3>& offset_m() const { return offset_m_; }

 private:
  Mission mission_{Mission::kHold};
  std::array<float, 3> offset_m_{};
};

// A hold point that the commanded velocity moves (integrated each step), with the commanded
// velocity as its velocity reference and no acceleration; yaw the same with the yaw rate.
// start() puts the point where the vehicle is, so that switching to it is bumpless.
class StickHold {
 public:
  void start(const std::array<float, 3>& position_m, float yaw_rad) {
    point_m_ = position_m;
    yaw_rad_ = control::wrap_pi(yaw_rad);
  }
  [[nodiscard]] control::Setpoint next(const SetpointTick& tick) {
    for (std::size_t i = 0; i < 3; ++i) {
      point_m_[i] += tick.velocity_m_s[i] * tick.dt_s;
    }
    yaw_rad_ = control::wrap_pi(yaw_rad_ + tick.yaw_rate_rad_s * tick.dt_s);
    control::Setpoint sp;
    sp.x = {point_m_[0], tick.velocity_m_s[0], 0.0F};
    sp.y = {point_m_[1], tick.velocity_m_s[1], 0.0F};
    sp.z = {point_m_[2], tick.velocity_m_s[2], 0.0F};
    sp.yaw = {yaw_rad_, tick.yaw_rate_rad_s, 0.0F};
    return sp;
  }
  [[nodiscard]] const std::array<float, 3>& point_m() const { return point_m_; }
  [[nodiscard]] float yaw_rad() const { return yaw_rad_; }

 private:
  std::array<float, 3> point_m_{};
  float yaw_rad_{0.0F};
};

static_assert(SetpointSource<MissionPlayer>);
static_assert(SetpointSource<StickHold>);

}  // namespace windhover::app
