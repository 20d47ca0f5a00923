// No allocation after initialization: 100,000 flight-loop steps under a counting global
// operator new and malloc, with Eigen's run-time no-malloc check armed, must allocate nothing.
// This binary compiles the control library's sources itself with EIGEN_RUNTIME_NO_MALLOC and with
// assertions on (see CMakeLists.txt), so that Eigen's check is live, which it is not under NDEBUG.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include "firmware/app/flight_loop.hpp"
#include "hal/memory/memory_hal.hpp"
#include "sil/config/airframe.hpp"
#include "sil/missions/mission_player.hpp"
#include "sil/sim/gain_file.hpp"
#include "tests/support/counting_allocator.hpp"

namespace windhover::app {
namespace {

using test_support::g_allocations;
using test_support::g_counting;

using Board = hal::memory::MemoryBoard<TelemetryRecord>;

TEST(FlightLoopAllocation, HundredThousandStepsAllocateNothing) {
  static_assert(EIGEN_RUNTIME_NO_MALLOC_DEFINED, "this test needs Eigen's run-time check");
  const control::VehicleParams<float> nominal = sil::load_airframe_by_name("iris").params.cast<float>();
  const control::ControllerConfig gains = sil::load_gains(sil::find_gains("iris")).config;
  LoopConfig config;
  config.telemetry_every_steps = 10;
  static Board board;
  static FlightLoop<Board, missions::MissionPlayer> loop(board, missions::MissionPlayer(missions::Mission::kFigure8));
  ASSERT_TRUE(loop.configure(nominal, gains, config).ok());
  board.arming.request(hal::ArmRequest::kArm);

  // Sanity: the counter sees an allocation when there is one.
  g_counting = true;
  void* volatile probe = std::malloc(16);  // volatile: the compiler may not drop the pair
  g_counting = false;
  std::free(probe);
  ASSERT_EQ(g_allocations.load(), 1U);
  g_allocations = 0;

  Eigen::internal::set_is_malloc_allowed(false);
  g_counting = true;
  for (int k = 0; k < 100000; ++k) {
    hal::StateSample s;
    s.timestamp_us = board.clock.now_ns() / 1000U;
    s.valid = true;
    const float t = static_cast<float>(k) * 1e-3F;
    s.position_m = {2.0F * std::sin(0.63F * t), std::sin(1.26F * t), 1.5F};
    s.velocity_m_s = {1.26F * std::cos(0.63F * t), 1.26F * std::cos(1.26F * t), 0.0F};
    s.attitude_rad = {0.05F * std::sin(3.0F * t), 0.05F * std::cos(3.0F * t), 0.0F};
    s.rotor_speed_valid = true;
    s.rotor_speed_rad_s = {790.0F, 800.0F, 795.0F, 805.0F};
    if (k % 997 == 500) {
      s.attitude_rad[0] = NAN;  // the rejection path runs too
    }
    board.state.publish(s);
    loop.step(board.clock.now_ns());
    board.clock.advance_ns(config.period_ns());
  }
  g_counting = false;
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_allocations.load(), 0U);
  EXPECT_EQ(loop.safety().mode(), FlightMode::kArmed);
  EXPECT_EQ(loop.steps(), 100000U);
  EXPECT_GT(loop.safety().counters().rejected_samples, 90U);
  EXPECT_EQ(board.telemetry.records(), 10000U);
}

}  // namespace
}  // namespace windhover::app
