// The flight loop flies exactly what the control library computes: the same ESC commands, step
// for step, as calling control::Cascade directly on the same states.
#include <gtest/gtest.h>

#include "firmware/app/flight_loop.hpp"
#include "hal/memory/memory_hal.hpp"
#include "sil/config/airframe.hpp"
#include "sil/missions/mission_player.hpp"
#include "sil/plant/plant.hpp"
#include "sil/plant/sensor_model.hpp"
#include "sil/sim/gain_file.hpp"

namespace windhover::app {
namespace {

using Board = hal::memory::MemoryBoard<TelemetryRecord>;

TEST(FlightLoopEquivalence, CommandsEqualTheControlLibraryCalledDirectly) {
  const sil::Airframe airframe = sil::load_airframe_by_name("iris");
  const control::VehicleParams<float> nominal = airframe.params.cast<float>();
  const control::ControllerConfig gains = sil::load_gains(sil::find_gains("iris")).config;
  LoopConfig config;
  config.rate_hz = 1000.0F;
  Board board;
  FlightLoop<Board, missions::MissionPlayer> loop(board, missions::MissionPlayer(missions::Mission::kFigure8));
  ASSERT_TRUE(loop.configure(nominal, gains, config).ok());
  control::Cascade direct;
  ASSERT_TRUE(direct.configure(nominal, gains, config.rate_hz).ok());

  // The loop flies the full-fidelity plant; the direct cascade sees the very same states.
  sil::Plant plant(airframe.params, sil::Fidelity::kFull, 1, nullptr);
  plant.reset(sil::hover_state(airframe.params, {0.0, 0.0, 1.5}));
  sil::SensorModel sensors(sil::SensorNoise{}, 0, 1, sil::Fidelity::kFull);
  constexpr double kDt = 1e-3;
  board.arming.request(hal::ArmRequest::kArm);
  int compared = 0;
  for (int k = 0; k < 3000; ++k) {
    const control::VehicleState v = sensors.measure(plant.state());
    board.state.publish(to_state_sample(v, board.clock.now_ns() / 1000U));
    loop.step(board.clock.now_ns());
    board.clock.advance_ns(config.period_ns());
    ASSERT_EQ(loop.safety().mode(), FlightMode::kArmed) << k;
    const control::CascadeOutput& out =
        direct.step(v, missions::mission_setpoint(missions::Mission::kFigure8, static_cast<float>(k) * 1e-3F));
    ASSERT_EQ(board.esc.last().raw, out.esc_raw) << "step " << k;
    ++compared;
    sil::ActuatorInput in;
    for (std::size_t i = 0; i < 4; ++i) {
      in.throttle[i] = static_cast<double>(control::EscMap::throttle_from_raw(board.esc.last().raw[i]));
    }
    plant.step(in, kDt);
  }
  EXPECT_EQ(compared, 3000);
  EXPECT_NEAR(plant.state().position_m.x(), 2.0 * std::sin(2.0 * 3.14159265 * 3.0 / 10.0), 0.2);  // it flew the figure
}

}  // namespace
}  // namespace windhover::app
