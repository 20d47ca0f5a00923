#include "firmware/control/esc_map.hpp"

#include <gtest/gtest.h>

#include "firmware/control/vehicle_params_check.hpp"
#include "test_params.hpp"

namespace windhover::control {
namespace {

TEST(EscMap, SpeedToThrottleAndBackIsIdentity) {
  const VehicleParams<float> p = testing::os4_params();
  EscMap map;
  map.configure(p);
  for (float w = 0.0F; w <= p.rotor_speed_max_rad_s; w += 7.0F) {
    const float throttle = map.throttle_for_speed(w);
    EXPECT_NEAR(map.speed_for_throttle(throttle), w, 1e-2F) << w;
  }
}

TEST(EscMap, ThrottleIsTheSteadyStateMotorVoltageOverTheBattery) {
  const VehicleParams<float> p = testing::os4_params();
  EscMap map;
  map.configure(p);
  const float w = 225.7F;  // OS4 hover
  EXPECT_NEAR(map.throttle_for_speed(w) * p.battery_voltage_V, motor_voltage_for_speed_V(p, w), 1e-4F);
}

TEST(EscMap, RawCommandCoversZeroTo8191AndSaturates) {
  EXPECT_EQ(EscMap::raw_from_throttle(0.0F), 0);
  EXPECT_EQ(EscMap::raw_from_throttle(1.0F), 8191);
  EXPECT_EQ(EscMap::raw_from_throttle(0.5F), 4096);  // 4095.5 rounds away from zero
  EXPECT_EQ(EscMap::raw_from_throttle(1.7F), 8191);
  EXPECT_EQ(EscMap::raw_from_throttle(-0.2F), 0);
  EXPECT_FLOAT_EQ(EscMap::throttle_from_raw(8191), 1.0F);
  EXPECT_FLOAT_EQ(EscMap::throttle_from_raw(-100), 0.0F);
  for (int raw = 0; raw <= 8191; raw += 13) {
    const auto r = static_cast<std::int16_t>(raw);
    EXPECT_EQ(EscMap::raw_from_throttle(EscMap::throttle_from_raw(r)), r);
  }
}

TEST(EscMap, ThrottleIsMonotoneInSpeed) {
  const VehicleParams<float> p = testing::os4_params();
  EscMap map;
  map.configure(p);
  float previous = -1.0F;
  for (float w = 0.0F; w <= p.rotor_speed_max_rad_s; w += 1.0F) {
    const float t = map.throttle_for_speed(w);
    EXPECT_GT(t, previous);
    previous = t;
  }
  EXPECT_LE(previous, 1.0F);
}

}  // namespace
}  // namespace windhover::control
