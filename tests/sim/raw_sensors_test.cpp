// The simulated raw sensors (sil/plant/raw_sensors.hpp) against what they model: the IMU's mean
// rate and specific force of a known motion, its noise against the datasheet density, the
// barometer's ISA pressure, the magnetometer's field in the body, the GNSS fix's latency and
// error statistics, the motion capture's latency, the IMU faults, and seeded repeatability.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firmware/estimation/atmosphere.hpp"
#include "sil/plant/raw_sensors.hpp"

namespace windhover::sil {
namespace {

constexpr double kG = 9.80665;

// A quiet model: no noise, no biases, no vibration, unless a test turns them on.
RawSensorParams quiet() {
  RawSensorParams p;
  p.imu.gyro_noise_density_rad_s_sqrt_hz = 0.0;
  p.imu.accel_noise_density_m_s2_sqrt_hz = 0.0;
  p.imu.gyro_turn_on_bias_max_rad_s = 0.0;
  p.imu.accel_turn_on_bias_max_m_s2 = 0.0;
  p.imu.accel_calibration_residual_max_m_s2 = 0.0;
  p.imu.gyro_bias_random_walk_rad_s2_sqrt_hz = 0.0;
  p.imu.accel_bias_random_walk_m_s3_sqrt_hz = 0.0;
  p.imu.vibration_accel_m_s2_at_1000_rad_s = 0.0;
  p.imu.vibration_gyro_rad_s_at_1000_rad_s = 0.0;
  p.baro.noise_Pa = 0.0;
  p.baro.drift_Pa_sqrt_s = 0.0;
  p.mag.noise_gauss = 0.0;
  p.mag.hard_iron_residual_gauss = {0.0, 0.0, 0.0};
  p.gnss.horizontal_sigma_m = 0.0;
  p.gnss.vertical_sigma_m = 0.0;
  p.gnss.white_position_noise_m = 0.0;
  p.gnss.velocity_sigma_m_s = 0.0;
  p.ext.position_sigma_m = 0.0;
  p.ext.yaw_sigma_rad = 0.0;
  return p;
}

PlantState at(const Eigen::Vector3d& euler, const Eigen::Vector3d& position = Eigen::Vector3d::Zero(),
              const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero()) {
  PlantState x;
  x.attitude_rad = euler;
  x.position_m = position;
  x.velocity_m_s = velocity;
  return x;
}

TEST(RawSensors, ImuReportsMeanRateAndSpecificForceOfTheInterval) {
  RawSensorModel m(quiet(), kG, 1);
  // Yawing at 0.5 rad/s while rolled 10 deg, and accelerating 2 m/s^2 north.
  const PlantState a = at({0.1745, 0.0, 0.30}, Eigen::Vector3d::Zero(), {1.0, 0.0, 0.0});
  const PlantState b = at({0.1745, 0.0, 0.30 + 0.5 * 0.001}, Eigen::Vector3d::Zero(), {1.0 + 2.0 * 0.001, 0.0, 0.0});
  m.sample(TruthInterval{a, b, 1000, 2000});
  hal::ImuSample s;
  ASSERT_TRUE(m.imu.next(s));
  EXPECT_EQ(s.timestamp_us, 2000U);
  EXPECT_FLOAT_EQ(s.dt_s, 0.001F);
  // Body rate of a pure yaw rate with roll phi: (0, sin(phi), cos(phi)) * psi_dot (Z-Y-X).
  EXPECT_NEAR(s.gyro_rad_s[0], 0.0, 1e-6);
  EXPECT_NEAR(s.gyro_rad_s[1], 0.5 * std::sin(0.1745), 1e-4);
  EXPECT_NEAR(s.gyro_rad_s[2], 0.5 * std::cos(0.1745), 1e-4);
  // Specific force: R^T (a + g e_z) at mid-interval.
  const Eigen::Quaterniond q = attitude_quaternion({0.1745, 0.0, 0.30 + 0.25 * 0.001});
  const Eigen::Vector3d f = q.conjugate() * Eigen::Vector3d(2.0, 0.0, kG);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.accel_m_s2[static_cast<std::size_t>(i)], f(i), 2e-5) << i;
  }
  EXPECT_FALSE(m.imu.next(s));
}

TEST(RawSensors, ImuNoiseMatchesTheDatasheetDensity) {
  RawSensorParams p = quiet();
  p.imu.gyro_noise_density_rad_s_sqrt_hz = 4.887e-5;  // DS-000347
  p.imu.accel_noise_density_m_s2_sqrt_hz = 6.865e-4;
  RawSensorModel m(p, kG, 7);
  const PlantState x = at({0, 0, 0});
  double gyro_sq = 0.0;
  double accel_sq = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    m.sample(TruthInterval{x, x, 1000U * static_cast<std::uint64_t>(i), 1000U * static_cast<std::uint64_t>(i + 1)});
    hal::ImuSample s;
    ASSERT_TRUE(m.imu.next(s));
    gyro_sq += static_cast<double>(s.gyro_rad_s[0]) * s.gyro_rad_s[0];
    accel_sq += static_cast<double>(s.accel_m_s2[1]) * s.accel_m_s2[1];
    hal::BaroSample b;
    while (m.baro.next(b)) {
    }
    hal::MagSample g;
    while (m.mag.next(g)) {
    }
    hal::GnssSample f;
    while (m.gnss.next(f)) {
    }
  }
  // A 1 kHz interval mean of white noise of density n has sigma n / sqrt(1 ms); 20000 samples
  // estimate it within 2 % (the standard error of a standard deviation is sigma / sqrt(2 n)).
  EXPECT_NEAR(std::sqrt(gyro_sq / n), 4.887e-5 / std::sqrt(0.001), 0.02 * 4.887e-5 / std::sqrt(0.001));
  EXPECT_NEAR(std::sqrt(accel_sq / n), 6.865e-4 / std::sqrt(0.001), 0.02 * 6.865e-4 / std::sqrt(0.001));
}

TEST(RawSensors, TurnOnBiasesStayWithinTheDatasheetOffsetsAndRepeatPerSeed) {
  RawSensorParams p = quiet();
  p.imu.gyro_turn_on_bias_max_rad_s = 8.727e-3;
  p.imu.accel_turn_on_bias_max_m_s2 = 0.196;
  double spread = 0.0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    RawSensorModel m(p, kG, seed);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(m.gyro_bias_rad_s()(i)), 8.727e-3);
      EXPECT_LE(std::abs(m.accel_bias_m_s2()(i)), 0.196);
    }
    spread = std::fmax(spread, std::abs(m.gyro_bias_rad_s()(0)));
    RawSensorModel again(p, kG, seed);
    EXPECT_EQ(again.gyro_bias_rad_s(), m.gyro_bias_rad_s());
    // Calibrated: the accelerometer keeps only the residual.
    RawSensorParams calibrated = p;
    calibrated.imu.accel_calibration_residual_max_m_s2 = 0.0196;
    RawSensorModel c(calibrated, kG, seed);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(c.accel_bias_m_s2()(i)), 0.0196);
    }
  }
  EXPECT_GT(spread, 0.5 * 8.727e-3);  // drawn across the range, not all zero
}

TEST(RawSensors, BarometerIsIsaPressureAtTheOriginAltitudePlusHeight) {
  RawSensorParams p = quiet();
  p.baro.origin_altitude_m = 250.0;
  RawSensorModel m(p, kG, 1);
  const PlantState x = at({0, 0, 0}, {0, 0, 12.0});
  m.sample(TruthInterval{x, x, 0, 1000});
  hal::BaroSample b;
  ASSERT_TRUE(m.baro.next(b));
  EXPECT_NEAR(estimation::isa_height_m(b.pressure_Pa), 262.0, 0.05);
  EXPECT_FLOAT_EQ(b.temperature_K, 308.15F);
  // 50 Hz: the next sample 20 ms later, none before.
  for (std::uint64_t t = 1000; t < 20000; t += 1000) {
    m.sample(TruthInterval{x, x, t, t + 1000});
    EXPECT_EQ(m.baro.next(b), t + 1000 == 20000) << t;
  }
}

TEST(RawSensors, MagnetometerReadsTheWorldFieldInTheBody) {
  RawSensorParams p = quiet();
  p.mag.hard_iron_residual_gauss = {0.003, -0.002, 0.002};
  RawSensorModel m(p, kG, 1);
  const Eigen::Vector3d w = m.world_field_gauss();
  EXPECT_NEAR(w.norm(), 0.50, 1e-12);
  EXPECT_LT(w.z(), 0.0);                                                           // pointing down (z up)
  EXPECT_NEAR(-std::atan2(w.y(), w.x()), 3.0 * 3.141592653589793 / 180.0, 1e-12);  // declination east (east is -y)
  const Eigen::Vector3d euler(0.2, -0.1, 1.0);
  const PlantState x = at(euler);
  m.sample(TruthInterval{x, x, 0, 1000});
  hal::MagSample s;
  ASSERT_TRUE(m.mag.next(s));
  const Eigen::Vector3d expected = attitude_quaternion(euler).conjugate() * w + Eigen::Vector3d(0.003, -0.002, 0.002);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.field_gauss[static_cast<std::size_t>(i)], expected(i), 1e-7);
  }
}

TEST(RawSensors, GnssFixArrivesItsLatencyAfterItWasTaken) {
  RawSensorParams p = quiet();
  p.gnss.latency_s = 0.11;
  RawSensorModel m(p, kG, 1);
  std::vector<hal::GnssSample> fixes;
  for (std::uint64_t t = 0; t < 400000; t += 2500) {  // 400 Hz for 0.4 s, moving north at 3 m/s
    const PlantState a = at({0, 0, 0}, {3.0 * static_cast<double>(t) * 1e-6, 0, 1}, {3.0, 0, 0});
    const PlantState b = at({0, 0, 0}, {3.0 * static_cast<double>(t + 2500) * 1e-6, 0, 1}, {3.0, 0, 0});
    m.sample(TruthInterval{a, b, t, t + 2500});
    hal::GnssSample g;
    while (m.gnss.next(g)) {
      EXPECT_LE(g.timestamp_us, t + 2500);  // not before it arrived
      fixes.push_back(g);
    }
  }
  // Fixes taken at 2.5, 100, 200, 300 ms (the first interval end at or after each 100 ms
  // schedule point), arrived 110 ms later: those taken by 290 ms are in.
  ASSERT_EQ(fixes.size(), 3U);
  for (const hal::GnssSample& g : fixes) {
    EXPECT_EQ(g.timestamp_us - g.fix_time_us, 110000U);
    EXPECT_NEAR(g.position_m[0], 3.0 * static_cast<double>(g.fix_time_us) * 1e-6, 1e-5);  // at its fix time
    EXPECT_EQ(g.fix_type, hal::GnssFixType::k3D);
  }
  EXPECT_EQ(fixes[1].fix_time_us, 100000U);
  EXPECT_EQ(fixes[2].sequence, 2U);
}

TEST(RawSensors, GnssErrorIsSlowWithItsStationarySigma) {
  RawSensorParams p = quiet();
  p.gnss.horizontal_sigma_m = 1.27;
  p.gnss.error_correlation_time_s = 30.0;
  RawSensorModel m(p, kG, 3);
  const PlantState x = at({0, 0, 0});
  double sum_sq = 0.0;
  double step_sq = 0.0;
  int n = 0;
  double previous = 0.0;
  // 2000 s of fixes at 10 Hz, sampled in 10 ms intervals.
  for (std::uint64_t t = 0; t < 2000000000ULL; t += 10000) {
    const std::uint32_t before = m.gnss_fixes_taken();
    m.sample(TruthInterval{x, x, t, t + 10000});
    hal::GnssSample g;
    while (m.gnss.next(g)) {
    }
    if (m.gnss_fixes_taken() != before) {
      const double e = m.gnss_error_m().x();
      sum_sq += e * e;
      if (n > 0) {
        step_sq += (e - previous) * (e - previous);
      }
      previous = e;
      ++n;
    }
  }
  // Stationary sigma within 15 % (about 33 correlation times of data); fix-to-fix change
  // sigma * sqrt(2 (1 - exp(-0.1/30))) = 0.10 m: a wandering error, not white noise.
  EXPECT_NEAR(std::sqrt(sum_sq / n), 1.27, 0.15 * 1.27);
  EXPECT_NEAR(std::sqrt(step_sq / (n - 1)), 1.27 * std::sqrt(2.0 * (1.0 - std::exp(-0.1 / 30.0))), 0.01);
}

TEST(RawSensors, MotionCaptureIndoorsArrivesLateAndNoGnss) {
  RawSensorParams p = quiet();
  p.profile = SensorProfile::kIndoor;
  RawSensorModel m(p, kG, 1);
  int poses = 0;
  for (std::uint64_t t = 0; t < 100000; t += 1000) {
    const PlantState x = at({0, 0, 4.0}, {1, 2, 3});
    m.sample(TruthInterval{x, x, t, t + 1000});
    hal::ExtPositionSample e;
    while (m.ext.next(e)) {
      EXPECT_EQ(e.timestamp_us - e.measurement_time_us, 10000U);
      EXPECT_FLOAT_EQ(e.position_m[1], 2.0F);
      EXPECT_NEAR(e.yaw_rad, 4.0 - 2.0 * 3.141592653589793, 1e-6);  // wrapped
      ++poses;
    }
    hal::GnssSample g;
    EXPECT_FALSE(m.gnss.next(g));
  }
  EXPECT_EQ(poses, 10);  // 100 Hz, taken from 1 ms on, the last 10 ms not yet arrived
}

TEST(RawSensors, StuckImuRepeatsItsValuesAndLostImuSendsNothing) {
  for (const FaultKind fault : {FaultKind::kStuck, FaultKind::kLost}) {
    RawSensorParams p = quiet();
    p.imu.gyro_noise_density_rad_s_sqrt_hz = 4.887e-5;
    p.faults[0] = SensorFault{FaultSensor::kImu, fault, 0.0105, 0.0, 0.0};
    RawSensorModel m(p, kG, 1);
    const PlantState x = at({0, 0, 0});
    hal::ImuSample last_good;
    int after = 0;
    for (std::uint64_t t = 0; t < 20000; t += 1000) {
      m.sample(TruthInterval{x, x, t, t + 1000});
      hal::ImuSample s;
      const bool got = m.imu.next(s);
      if (t + 1000 < 10500) {
        ASSERT_TRUE(got);
        last_good = s;
      } else if (fault == FaultKind::kLost) {
        EXPECT_FALSE(got) << t;
      } else {
        ASSERT_TRUE(got);
        EXPECT_EQ(s.timestamp_us, t + 1000);
        EXPECT_EQ(s.gyro_rad_s, last_good.gyro_rad_s);
        ++after;
      }
    }
    EXPECT_EQ(after, fault == FaultKind::kStuck ? 10 : 0);
  }
}

TEST(RawSensors, RefusesParametersOutOfRangeByName) {
  RawSensorParams p;
  p.gnss.latency_s = 0.5;
  try {
    RawSensorModel m(p, kG, 1);
    FAIL() << "accepted a 0.5 s GNSS latency";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'gnss.latency_s'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0.000000, 0.300000]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace windhover::sil
