// The whole flight loop (app::FlightLoop) replayed over recorded states, on a board of memory
// parts (hal/memory): the clock advances one period per step, each recorded state is published as
// a fresh sample stamped now, and the loop is asked to arm on the first step. The loop computes
// its own setpoints (the stimulus's mission) and checks every sample, as it does in flight. Used
// by the recorder and the host test (x86-64) and by the Cortex-M7 image, so all three run
// exactly this code. No heap.
#pragma once

#include <cstdint>

#include "firmware/app/flight_loop.hpp"
#include "firmware/app/loop_config.hpp"
#include "firmware/app/telemetry_record.hpp"
#include "hal/memory/memory_hal.hpp"

namespace windhover::boards::equivalence {

class LoopReplay {
 public:
  using Board = hal::memory::MemoryBoard<app::TelemetryRecord>;

  [[nodiscard]] control::ConfigIssue configure(const control::VehicleParams<float>& nominal,
                                               const control::ControllerConfig& gains, float rate_hz,
                                               app::Mission mission) {
    app::LoopConfig config;
    config.rate_hz = rate_hz;
    config.mission = mission;
    period_ns_ = config.period_ns();
    return loop_.configure(nominal, gains, config);
  }

  // One loop step on this state; returns the command the loop wrote to its ESC output.
  const hal::EscCommand& step(const control::VehicleState& state) {
    if (first_) {
      board_.arming.request(hal::ArmRequest::kArm);
      first_ = false;
    }
    board_.state.publish(app::to_state_sample(state, board_.clock.now_ns() / 1000U));
    loop_.step(board_.clock.now_ns());
    board_.clock.advance_ns(period_ns_);
    return board_.esc.last();
  }

  [[nodiscard]] const app::FlightLoop<Board>& loop() const { return loop_; }

 private:
  Board board_{};
  app::FlightLoop<Board> loop_{board_};
  std::uint64_t period_ns_{1'000'000U};
  bool first_{true};
};

}  // namespace windhover::boards::equivalence
