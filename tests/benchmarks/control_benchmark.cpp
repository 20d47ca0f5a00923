// Cost of one full control step in float: six observers, six sliding-mode channels, attitude
// references with their command filters, mixer and ESC map (control::Cascade::step).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "firmware/control/cascade.hpp"
#include "sil/config/airframe.hpp"
#include "sil/sim/gain_file.hpp"

namespace windhover::control {
namespace {

// A ring of varied states around a figure-eight, so that every branch is exercised as in flight.
constexpr std::size_t kStates = 1024;

struct Inputs {
  std::array<VehicleState, kStates> state{};
  std::array<Setpoint, kStates> setpoint{};
};

Inputs make_inputs() {
  Inputs in;
  for (std::size_t i = 0; i < kStates; ++i) {
    const float t = static_cast<float>(i) * 1e-3F;
    VehicleState& s = in.state[i];
    s.attitude_rad = Vec3f(0.1F * std::sin(7.0F * t), -0.08F * std::cos(5.0F * t), 0.05F * std::sin(t));
    s.body_rate_rad_s = Vec3f(0.7F * std::cos(7.0F * t), 0.4F * std::sin(5.0F * t), 0.05F * std::cos(t));
    s.position_m = Vec3f(2.0F * std::sin(0.63F * t), std::sin(1.26F * t), 1.5F + 0.01F * std::sin(3.0F * t));
    s.velocity_m_s = Vec3f(1.26F * std::cos(0.63F * t), 1.26F * std::cos(1.26F * t), 0.03F * std::cos(3.0F * t));
    s.rotor_speed_valid = true;
    s.rotor_speed_rad_s = {790.0F + 10.0F * std::sin(7.0F * t), 800.0F, 795.0F, 805.0F - 10.0F * std::sin(7.0F * t)};
    Setpoint& sp = in.setpoint[i];
    sp.x = {2.0F * std::sin(0.63F * t), 1.26F * std::cos(0.63F * t), -0.79F * std::sin(0.63F * t)};
    sp.y = {std::sin(1.26F * t), 1.26F * std::cos(1.26F * t), -1.58F * std::sin(1.26F * t)};
    sp.z = {1.5F, 0.0F, 0.0F};
  }
  return in;
}

void BM_CascadeStep(benchmark::State& bench) {
  const auto airframe = sil::load_airframe_by_name("iris").params.cast<float>();
  const auto gains = sil::load_gains(sil::find_gains("iris")).config;
  Cascade cascade;
  if (!cascade.configure(airframe, gains, 1000.0F).ok()) {
    bench.SkipWithError("configuration rejected");
    return;
  }
  static const Inputs inputs = make_inputs();
  std::size_t i = 0;
  for (auto _ : bench) {
    const CascadeOutput& out = cascade.step(inputs.state[i], inputs.setpoint[i]);
    benchmark::DoNotOptimize(out.esc_raw);
    i = (i + 1) % kStates;
  }
}
BENCHMARK(BM_CascadeStep);

}  // namespace
}  // namespace windhover::control

// ---- one flight-loop step with in-memory HAL implementations (hal/memory): sample check, safety,
// cascade, ESC command, telemetry every 10th step, supervisor.
#include "firmware/app/flight_loop.hpp"
#include "hal/memory/memory_hal.hpp"
#include "sil/missions/mission_player.hpp"

namespace windhover::app {
namespace {

using MemoryBoard = hal::memory::MemoryBoard<TelemetryRecord>;

void BM_FlightLoopStep(benchmark::State& bench) {
  const auto airframe = sil::load_airframe_by_name("iris").params.cast<float>();
  const auto gains = sil::load_gains(sil::find_gains("iris")).config;
  static MemoryBoard board;
  static FlightLoop<MemoryBoard, missions::MissionPlayer> loop(board,
                                                               missions::MissionPlayer(missions::Mission::kFigure8));
  LoopConfig config;
  if (!loop.configure(airframe, gains, config).ok()) {
    bench.SkipWithError("configuration rejected");
    return;
  }
  board.arming.request(hal::ArmRequest::kArm);
  std::uint64_t k = 0;
  for (auto _ : bench) {
    hal::StateSample s;
    s.timestamp_us = board.clock.now_ns() / 1000U;
    s.valid = true;
    const float t = static_cast<float>(k++ % 100000) * 1e-3F;
    s.position_m = {2.0F * std::sin(0.63F * t), std::sin(1.26F * t), 1.5F};
    s.attitude_rad = {0.05F * std::sin(3.0F * t), 0.05F * std::cos(3.0F * t), 0.0F};
    board.state.publish(s);
    loop.step(board.clock.now_ns());
    board.clock.advance_ns(config.period_ns());
    benchmark::DoNotOptimize(board.esc.last());
  }
  if (loop.safety().mode() != FlightMode::kArmed) {
    bench.SkipWithError("the loop left armed mode");
  }
}
BENCHMARK(BM_FlightLoopStep);

}  // namespace
}  // namespace windhover::app
