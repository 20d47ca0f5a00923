// The whole flight loop (app::FlightLoop) replayed over recorded states, on a board of memory
// parts (hal/memory): the clock advances one period per step, each recorded state is published as
// a fresh sample stamped now, and the loop is asked to arm on the first step. The loop computes
// its own setpoints (the stimulus's mission, through sil/missions/ MissionPlayer) and checks every
// sample, as it does in flight. Used
// by the recorder and the host test (x86-64) and by the Cortex-M7 image, so all three run
// exactly this code. No heap.
#pragma once

#include <cstdint>
#include <optional>

#include "firmware/app/flight_loop.hpp"
#include "firmware/app/loop_config.hpp"
#include "firmware/app/telemetry_record.hpp"
#include "hal/memory/memory_hal.hpp"
#include "sil/missions/mission_player.hpp"

namespace windhover::boards::equivalence {

class LoopReplay {
 public:
  using Board = hal::memory::MemoryBoard<app::TelemetryRecord>;
  using Loop = app::FlightLoop<Board, missions::MissionPlayer>;

  [[nodiscard]] control::ConfigIssue configure(const control::VehicleParams<float>& nominal,
                                               const control::ControllerConfig& gains, float rate_hz,
                                               missions::Mission mission) {
    app::LoopConfig config;
    config.rate_hz = rate_hz;
    period_ns_ = config.period_ns();
    // The mission is the loop's mission source, given at construction: the loop is made here, in
    // place (no heap), once the stimulus has said which.
    loop_.emplace(board_, missions::MissionPlayer(mission));
    return loop_->configure(nominal, gains, config);
  }

  // One loop step on this state; returns the command the loop wrote to its ESC output.
  const hal::EscCommand& step(const control::VehicleState& state) {
    if (first_) {
      board_.arming.request(hal::ArmRequest::kArm);
      first_ = false;
    }
    board_.state.publish(app::to_state_sample(state, board_.clock.now_ns() / 1000U));
    loop_->step(board_.clock.now_ns());
    board_.clock.advance_ns(period_ns_);
    return board_.esc.last();
  }

  [[nodiscard]] const Loop& loop() const { return *loop_; }

 private:
  Board board_{};
  std::optional<Loop> loop_;
  std::uint64_t period_ns_{1'000'000U};
  bool first_{true};
};

}  // namespace windhover::boards::equivalence
