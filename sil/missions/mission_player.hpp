// The scripted missions (mission.hpp) as the flight loop's mission source: a type that satisfies
// app::MissionSource (firmware/app/setpoint_source.hpp), so that FlightLoop<Board, MissionPlayer>
// flies a mission without the flight firmware carrying one (docs/pilot.md, "Modes and the
// setpoint contract"). The loop starts it at arming (or on the mode switch's high position) with
// the offset of its origin in the state's frame, and asks it each flown step for the mission at
// the time since then, moved by that offset: the same arithmetic, bit for bit, as when the
// missions were compiled into the loop (ctest -L baselines, the equivalence tests).
#pragma once

#include <array>

#include "firmware/app/setpoint_source.hpp"
#include "firmware/control/types.hpp"
#include "sil/missions/mission.hpp"

namespace windhover::missions {

class MissionPlayer {
 public:
  constexpr MissionPlayer() = default;
  constexpr explicit MissionPlayer(Mission mission) : mission_(mission) {}

  [[nodiscard]] constexpr Mission mission() const { return mission_; }
  // The mission at t = 0 in its own frame: where it starts (MissionFrame::kFromArming moves it
  // there from the arming point) and the arming check's first setpoint.
  [[nodiscard]] control::Setpoint first_setpoint() const { return mission_setpoint(mission_, 0.0F); }
  // From t = 0, its origin offset_m from the mission's own in the state's frame.
  void start(const std::array<float, 3>& offset_m) { offset_m_ = offset_m; }
  [[nodiscard]] control::Setpoint next(const app::SetpointTick& tick) const {
    return app::shifted(mission_setpoint(mission_, tick.t_s), offset_m_);
  }
  [[nodiscard]] const std::array<float, 3>& offset_m() const { return offset_m_; }

 private:
  Mission mission_{Mission::kHold};
  std::array<float, 3> offset_m_{};
};

static_assert(app::MissionSource<MissionPlayer>);

}  // namespace windhover::missions
