// The setpoint contract: what the flight loop asks each flown step for the setpoint it flies
// (docs/pilot.md, "Modes and the setpoint contract"). Two roles: the mission source (what the loop
// flies without a pilot, and on the mode switch's high position), a MissionSource the loop is
// instantiated with, and the stick-driven hold here (a point that velocity commands move, the
// position/altitude hold mode and the RC-loss land and hold). The flight firmware carries no
// scripted mission: its mission source is PointHold below; the test missions and their player
// are host code (sil/missions/). No allocation, no virtual calls: the loop owns one of each.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>

#include "firmware/control/euler_kinematics.hpp"
#include "firmware/control/types.hpp"

namespace windhover::app {

// What a source is told each flown step.
struct SetpointTick {
  float t_s{0.0F};                      // time since the source was started (steps since then x dt: judged by time)
  float dt_s{0.0F};                     // the loop's period
  std::array<float, 3> velocity_m_s{};  // commanded velocity, world frame (the hold only)
  float yaw_rate_rad_s{0.0F};           // commanded yaw rate (the hold only)
};

template <typename S>
concept SetpointSource = requires(S& source, const SetpointTick& tick) {
  { source.next(tick) } -> std::same_as<control::Setpoint>;
};

// Where the mission source's coordinates are measured from.
//   kAbsolute   the state's own frame: right when that frame has a surveyed origin (the simulator's
//               truth, motion capture), where the vehicle stands at the mission's start point.
//   kFromArming the mission is moved so that its start point is where the estimate puts the vehicle
//               when it arms (as PX4 and ArduPilot set home at arming). A GNSS-referenced estimate
//               has no surveyed origin: its frame is off by the receiver's error, metres vertically,
//               and that error wanders (docs/estimator.md, section 12), so an absolute mission would
//               command a jump of that size at arming (which the thrust check refuses) and the
//               arming would wait for the error to happen to be small. Yaw stays absolute (north).
enum class MissionFrame : std::uint8_t { kAbsolute = 0, kFromArming = 1 };

// A setpoint in a frame whose origin is offset_m from the source's own (kFromArming).
[[nodiscard]] inline control::Setpoint shifted(control::Setpoint sp, const std::array<float, 3>& offset_m) {
  sp.x.pos += offset_m[0];
  sp.y.pos += offset_m[1];
  sp.z.pos += offset_m[2];
  return sp;
}

// The mission source: a SetpointSource that starts over from t = 0 with its origin at offset_m in
// the state's frame, and says its setpoint at t = 0 in its own frame before it is started (where
// it begins, for MissionFrame::kFromArming and the bumpless switch to it, and the arming thrust
// check's dry run). next() gets the time since start(); it must not allocate or block.
template <typename S>
concept MissionSource = SetpointSource<S> && requires(S& source, const S& c, const std::array<float, 3>& offset_m) {
  { c.first_setpoint() } -> std::same_as<control::Setpoint>;
  source.start(offset_m);
};

// The flight image's mission source: hold the origin of its frame, yaw north. Started from the
// arming point (MissionFrame::kFromArming) or where the vehicle is when the pilot selects it, it
// is a position hold there; it carries no scripted path (docs/pilot.md).
class PointHold {
 public:
  [[nodiscard]] control::Setpoint first_setpoint() const { return control::Setpoint{}; }
  void start(const std::array<float, 3>& offset_m) { offset_m_ = offset_m; }
  [[nodiscard]] control::Setpoint next(const SetpointTick& /*tick*/) const {
    return shifted(control::Setpoint{}, offset_m_);
  }

 private:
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

static_assert(MissionSource<PointHold>);
static_assert(SetpointSource<StickHold>);

}  // namespace windhover::app
