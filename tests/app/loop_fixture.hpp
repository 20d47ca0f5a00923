// A flight loop on a memory board, flying the OS4 with the tuned gains, for the loop tests: LoopTest
// on the test missions' hold (sil/missions/), LoopTestOn<PointHold> on the STM32H743 image's source.
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/flight_loop.hpp"
#include "hal/memory/memory_hal.hpp"
#include "sil/config/airframe.hpp"
#include "sil/missions/mission_player.hpp"
#include "sil/sim/gain_file.hpp"

namespace windhover::app::testing {

using Board = hal::memory::MemoryBoard<TelemetryRecord>;

inline hal::StateSample hover_sample(std::uint64_t now_us, float z_m = 1.5F) {
  hal::StateSample s;
  s.timestamp_us = now_us;
  s.valid = true;
  s.position_m = {0.0F, 0.0F, z_m};
  return s;
}

template <typename MissionT>
class LoopTestOn : public ::testing::Test {
 protected:
  void SetUp() override {
    nominal_ = sil::load_airframe_by_name("os4").params.cast<float>();
    gains_ = sil::load_gains(sil::find_gains("os4")).config;
    config_.rate_hz = 1000.0F;
    ASSERT_TRUE(loop_.configure(nominal_, gains_, config_).ok());
  }

  [[nodiscard]] std::uint64_t now_us() const { return board_.clock.now_ns() / 1000U; }

  // Publishes a fresh sample stamped now, then runs one step and advances the clock one period.
  void step_with_fresh_state(float z_m = 1.5F) {
    board_.state.publish(hover_sample(now_us(), z_m));
    step();
  }
  void step() {
    loop_.step(board_.clock.now_ns());
    board_.clock.advance_ns(config_.period_ns());
  }
  void arm_with_fresh_state(float z_m = 1.5F) {
    board_.arming.request(hal::ArmRequest::kArm);
    step_with_fresh_state(z_m);
  }

  control::VehicleParams<float> nominal_{};
  control::ControllerConfig gains_{};
  LoopConfig config_{};
  Board board_{};
  FlightLoop<Board, MissionT> loop_{board_};
};

using LoopTest = LoopTestOn<missions::MissionPlayer>;  // MissionPlayer's default: the hold mission
static_assert(missions::MissionPlayer{}.mission() == missions::Mission::kHold);

}  // namespace windhover::app::testing
