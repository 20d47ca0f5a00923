// Sensor model (delay, noise, reproducibility), parameter mismatch and the seeded RNG.
#include "sil/plant/mismatch.hpp"
#include "sil/plant/random.hpp"
#include "sil/plant/rotor_model.hpp"
#include "sil/plant/sensor_model.hpp"
#include "tests/plant/test_vehicles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace windhover::sil {
namespace {

PlantState state_at(int k) {
  PlantState s;
  s.time_s = 1e-3 * k;
  s.attitude_rad = Eigen::Vector3d(0.001 * k, -0.002 * k, 0.003 * k);
  s.body_rate_rad_s = Eigen::Vector3d(0.1 * k, 0.2, -0.3);
  s.position_m = Eigen::Vector3d(1.0 * k, 2.0, 3.0);
  s.velocity_m_s = Eigen::Vector3d(-0.5 * k, 0.0, 1.0);
  s.rotor_speed_rad_s = {100.0 + k, 200.0, 300.0, 400.0};
  return s;
}

class SensorDelay : public ::testing::TestWithParam<int> {};

TEST_P(SensorDelay, OutputIsTheInputOfExactlyNStepsAgo) {
  const int n = GetParam();
  SensorModel sensor(SensorNoise{}, n, 1, Fidelity::kFull);
  for (int k = 0; k < 200; ++k) {
    const control::VehicleState m = sensor.measure(state_at(k));
    const int source = k >= n ? k - n : 0;  // while filling: the first measurement
    ASSERT_FLOAT_EQ(m.position_m.x(), static_cast<float>(source)) << "k " << k;
    ASSERT_FLOAT_EQ(m.rotor_speed_rad_s[0], static_cast<float>(100 + source));
    ASSERT_TRUE(m.rotor_speed_valid);
  }
}

INSTANTIATE_TEST_SUITE_P(Delays, SensorDelay, ::testing::Values(0, 1, 3, SensorModel::kMaxDelaySteps));

TEST(SensorModel, RejectsDelayBeyondCapacityAndNegativeNoise) {
  EXPECT_THROW(SensorModel(SensorNoise{}, SensorModel::kMaxDelaySteps + 1, 1, Fidelity::kFull), std::invalid_argument);
  EXPECT_THROW(SensorModel(SensorNoise{}, -1, 1, Fidelity::kFull), std::invalid_argument);
  SensorNoise bad;
  bad.velocity_m_s = -0.1;
  EXPECT_THROW(SensorModel(bad, 0, 1, Fidelity::kFull), std::invalid_argument);
}

TEST(SensorModel, NoiseFreeOutputIsTheStateInFloatAndNominalRotorSpeedsAreInvalid) {
  SensorModel sensor(SensorNoise{}, 0, 1, Fidelity::kNominal);
  const PlantState s = state_at(7);
  const control::VehicleState m = sensor.measure(s);
  EXPECT_EQ(m.attitude_rad, s.attitude_rad.cast<float>());
  EXPECT_EQ(m.body_rate_rad_s, s.body_rate_rad_s.cast<float>());
  EXPECT_EQ(m.velocity_m_s, s.velocity_m_s.cast<float>());
  EXPECT_FALSE(m.rotor_speed_valid);
}

std::vector<control::VehicleState> noisy_run(std::uint64_t seed, int n) {
  SensorNoise noise;
  noise.attitude_rad = 0.01;
  noise.body_rate_rad_s = 0.05;
  noise.position_m = 0.02;
  noise.velocity_m_s = 0.1;
  noise.rotor_speed_rad_s = 5.0;
  SensorModel sensor(noise, 2, seed, Fidelity::kFull);
  std::vector<control::VehicleState> out;
  for (int k = 0; k < n; ++k) {
    out.push_back(sensor.measure(state_at(0)));
  }
  return out;
}

TEST(SensorModel, NoiseIsReproducibleFromTheSeedAndHasTheGivenDeviation) {
  const auto a = noisy_run(11, 20000);
  const auto b = noisy_run(11, 20000);
  const auto c = noisy_run(12, 20000);
  double sum2 = 0.0;
  int differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].velocity_m_s, b[k].velocity_m_s);
    ASSERT_EQ(a[k].rotor_speed_rad_s, b[k].rotor_speed_rad_s);
    differing += a[k].velocity_m_s != c[k].velocity_m_s ? 1 : 0;
    const double e = static_cast<double>(a[k].velocity_m_s.x()) - state_at(0).velocity_m_s.x();
    sum2 += e * e;
  }
  EXPECT_GT(differing, 19990);
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(a.size())), 0.1, 0.005);
}

TEST(SensorModel, ResetRepeatsTheNoiseAndEmptiesTheDelayLine) {
  SensorNoise noise;
  noise.position_m = 0.5;
  SensorModel sensor(noise, 3, 5, Fidelity::kFull);
  std::vector<float> first;
  for (int k = 0; k < 10; ++k) {
    first.push_back(sensor.measure(state_at(k)).position_m.y());
  }
  sensor.reset();
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(sensor.measure(state_at(k)).position_m.y(), first[static_cast<std::size_t>(k)]);
  }
}

TEST(Rng, SameSeedSameStreamDifferentStreamsDiffer) {
  Rng a(123);
  Rng b(123);
  Rng c(123, 1);
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t x = a.next_u64();
    ASSERT_EQ(x, b.next_u64());
    ASSERT_NE(x, c.next_u64());
  }
}

TEST(Rng, NormalHasZeroMeanAndUnitVariance) {
  Rng rng(2024);
  double sum = 0.0;
  double sum2 = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
}

TEST(Mismatch, ScalesEachParameterByItsFactorAndLeavesTheRest) {
  const control::VehicleParams<double> nominal = test::os4_params();
  MismatchSpec spec;
  spec.mass = 1.2;
  spec.inertia_x = 0.8;
  spec.inertia_y = 1.1;
  spec.inertia_z = 1.3;
  spec.motor_time_constant = 1.5;
  spec.thrust_coeff = 0.9;
  spec.torque_coeff = 1.05;
  const control::VehicleParams<double> truth = apply_mismatch(nominal, spec);
  EXPECT_DOUBLE_EQ(truth.mass_kg, 1.2 * nominal.mass_kg);
  EXPECT_DOUBLE_EQ(truth.inertia_x_kg_m2, 0.8 * nominal.inertia_x_kg_m2);
  EXPECT_DOUBLE_EQ(truth.inertia_y_kg_m2, 1.1 * nominal.inertia_y_kg_m2);
  EXPECT_DOUBLE_EQ(truth.inertia_z_kg_m2, 1.3 * nominal.inertia_z_kg_m2);
  EXPECT_DOUBLE_EQ(truth.thrust_coeff_N_s2, 0.9 * nominal.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(truth.torque_coeff_Nm_s2, 1.05 * nominal.torque_coeff_Nm_s2);
  EXPECT_DOUBLE_EQ(truth.arm_length_m, nominal.arm_length_m);
  EXPECT_DOUBLE_EQ(truth.motor_resistance_ohm, nominal.motor_resistance_ohm);
  EXPECT_DOUBLE_EQ(truth.battery_voltage_V, nominal.battery_voltage_V);
  // The time constant scales exactly by its factor (relative to the other factors' effect) ...
  control::VehicleParams<double> without_tau = nominal;
  without_tau.torque_coeff_Nm_s2 = truth.torque_coeff_Nm_s2;
  for (double w : {0.0, 150.0, 300.0}) {
    EXPECT_NEAR(motor_time_constant_s(truth, w), 1.5 * motor_time_constant_s(without_tau, w), 1e-15);
  }
  // ... and the steady-state throttle map does not change with it.
  MismatchSpec only_tau;
  only_tau.motor_time_constant = 2.0;
  const control::VehicleParams<double> slow = apply_mismatch(nominal, only_tau);
  EXPECT_DOUBLE_EQ(throttle_for_rotor_speed(slow, 200.0), throttle_for_rotor_speed(nominal, 200.0));
}

TEST(Mismatch, RejectsNonPositiveFactors) {
  MismatchSpec spec;
  spec.inertia_y = 0.0;
  EXPECT_THROW((void)apply_mismatch(test::os4_params(), spec), std::invalid_argument);
  spec.inertia_y = std::nan("");
  EXPECT_THROW((void)apply_mismatch(test::os4_params(), spec), std::invalid_argument);
}

}  // namespace
}  // namespace windhover::sil
