// The scripted test missions: the setpoint (with derivatives) the vehicle flies, as a function of
// the time since the mission started. Test code, not flight code: the flight firmware carries no
// mission (docs/pilot.md, "Modes and the setpoint contract"); the host programs and the tests fly
// these through MissionPlayer (mission_player.hpp), the setpoint source the flight loop is
// instantiated with. The same code flies in the in-process simulator, in SIL over CAN and in the
// board replays, so that their runs can be compared step by step.
//
//   kHold     hold (0, 0, 1.5) m, yaw 0
//   kStep     1 m steps in x (t = 2 s), y (6 s), z (10 s, from 1 m to 2 m), 0.5 rad of yaw (14 s)
//   kFigure8  x = 2 sin(2 pi t/10), y = sin(4 pi t/10), z = 1.5 m, yaw 0
//   kPaper    circle of radius 1 m at 0.5 rad/s through the start, altitude 1 m -> 2 m -> 1 m
//             (1 + 0.5 (1 - cos 0.5t)), yaw 0.3 sin(0.5 t): the references of the paper scenario
//             (the paper gives none; docs/paper.md)
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "firmware/control/types.hpp"

namespace windhover::missions {

enum class Mission : std::uint8_t { kPaper = 0, kHold = 1, kStep = 2, kFigure8 = 3 };

namespace detail {

inline control::AxisReference sine_axis(float amplitude, float w, float t, float phase_cos) {
  // amplitude * sin(w t) (phase_cos = 0) or amplitude * cos(w t) (phase_cos = 1), with derivatives.
  const float s = std::sin(w * t);
  const float c = std::cos(w * t);
  if (phase_cos == 0.0F) {
    return {amplitude * s, amplitude * w * c, -amplitude * w * w * s};
  }
  return {amplitude * c, -amplitude * w * s, -amplitude * w * w * c};
}

inline float step_at(float t_s, float at_s, float height) { return t_s >= at_s ? height : 0.0F; }

}  // namespace detail

[[nodiscard]] inline control::Setpoint mission_setpoint(Mission mission, float t_s) {
  control::Setpoint sp;
  switch (mission) {
    case Mission::kPaper: {
      constexpr float kW = 0.5F;
      sp.x = detail::sine_axis(1.0F, kW, t_s, 0.0F);
      const control::AxisReference c = detail::sine_axis(1.0F, kW, t_s, 1.0F);
      sp.y = {1.0F - c.pos, -c.vel, -c.acc};  // 1 - cos(wt)
      sp.z = {1.0F + 0.5F * (1.0F - c.pos), -0.5F * c.vel, -0.5F * c.acc};
      sp.yaw = detail::sine_axis(0.3F, kW, t_s, 0.0F);
      break;
    }
    case Mission::kHold:
      sp.z = {1.5F, 0.0F, 0.0F};
      break;
    case Mission::kStep:
      sp.x.pos = detail::step_at(t_s, 2.0F, 1.0F);
      sp.y.pos = detail::step_at(t_s, 6.0F, 1.0F);
      sp.z.pos = 1.0F + detail::step_at(t_s, 10.0F, 1.0F);
      sp.yaw.pos = detail::step_at(t_s, 14.0F, 0.5F);
      break;
    case Mission::kFigure8: {
      constexpr float kTwoPi = 2.0F * std::numbers::pi_v<float>;
      sp.x = detail::sine_axis(2.0F, kTwoPi / 10.0F, t_s, 0.0F);
      sp.y = detail::sine_axis(1.0F, 2.0F * kTwoPi / 10.0F, t_s, 0.0F);
      sp.z = {1.5F, 0.0F, 0.0F};
      break;
    }
  }
  return sp;
}

}  // namespace windhover::missions
