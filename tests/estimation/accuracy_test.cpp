// Accuracy on synthetic flights (docs/estimator.md, section 9): the project's goals are attitude
// RMS error roll/pitch <= 0.5 deg and yaw <= 2 deg, velocity RMS <= 0.1 m/s, and position within
// 1.3 x the GNSS error RMS. Scored from 10 s on (alignment and the first convergence excluded).
#include <gtest/gtest.h>

#include <cstdio>

#include "synthetic.hpp"

namespace windhover::estimation::test {
namespace {

void expect_goals(const char* name, const Scored& r) {
  std::printf(
      "%s: roll %.3f pitch %.3f yaw %.3f deg RMS, velocity %.4f m/s RMS, position %.3f m RMS "
      "(GNSS error %.3f m RMS)\n",
      name, r.errors.roll_deg(), r.errors.pitch_deg(), r.errors.yaw_deg(), r.errors.velocity_m_s(),
      r.errors.position_m(), r.gnss_error_rms_m);
  ASSERT_TRUE(r.aligned);
  ASSERT_GT(r.errors.n, 1000U);
  EXPECT_LE(r.errors.roll_deg(), 0.5);
  EXPECT_LE(r.errors.pitch_deg(), 0.5);
  EXPECT_LE(r.errors.yaw_deg(), 2.0);
  EXPECT_LE(r.errors.velocity_m_s(), 0.1);
  EXPECT_LE(r.errors.position_m(), 1.3 * r.gnss_error_rms_m);
  EXPECT_TRUE(r.health.healthy);
  EXPECT_TRUE(r.health.position_valid);
}

TEST(EskfAccuracy, StaticTiltedMeetsGoals) {
  Scenario sc;
  sc.trajectory.path = Path::kStatic;
  sc.trajectory.static_roll_rad = 4.0 * kDegToRad;
  sc.trajectory.static_pitch_rad = -3.0 * kDegToRad;
  sc.trajectory.yaw0_rad = 30.0 * kDegToRad;
  sc.seed = 11;
  Eskf eskf;
  expect_goals("static", fly(sc, 60.0, 10.0, eskf));
}

TEST(EskfAccuracy, CircleMeetsGoals) {
  Scenario sc;
  sc.trajectory.path = Path::kCircle;
  sc.trajectory.start_s = 2.0;
  sc.setup.gnss_latency_s = 0.15;
  sc.seed = 12;
  Eskf eskf;
  expect_goals("circle", fly(sc, 60.0, 10.0, eskf));
}

TEST(EskfAccuracy, FigureEightMeetsGoals) {
  Scenario sc;
  sc.trajectory.path = Path::kFigureEight;
  sc.trajectory.start_s = 2.0;
  sc.setup.gnss_latency_s = 0.15;
  sc.seed = 13;
  Eskf eskf;
  expect_goals("figure-eight", fly(sc, 60.0, 10.0, eskf));
}

// With motion capture instead of GNSS the position follows the cameras to millimetres.
TEST(EskfAccuracy, FigureEightOnMotionCapture) {
  Scenario sc;
  sc.trajectory.path = Path::kFigureEight;
  sc.trajectory.start_s = 2.0;
  sc.setup.gnss_enabled = false;
  sc.setup.ext_enabled = true;
  sc.seed = 14;
  Eskf eskf;
  const Scored r = fly(sc, 30.0, 10.0, eskf);
  std::printf("mocap figure-eight: roll %.3f pitch %.3f yaw %.3f deg RMS, velocity %.4f m/s, position %.4f m RMS\n",
              r.errors.roll_deg(), r.errors.pitch_deg(), r.errors.yaw_deg(), r.errors.velocity_m_s(),
              r.errors.position_m());
  EXPECT_LE(r.errors.roll_deg(), 0.5);
  EXPECT_LE(r.errors.pitch_deg(), 0.5);
  EXPECT_LE(r.errors.yaw_deg(), 2.0);
  EXPECT_LE(r.errors.velocity_m_s(), 0.1);
  EXPECT_LE(r.errors.position_m(), 0.01);
  EXPECT_TRUE(r.health.position_valid);
}

// Injected IMU biases are learnt on the figure-eight: its changing heading and accelerations make
// the horizontal accel biases observable apart from tilt. (The circle's constant yaw rate r leaves
// a mode unobservable: a body-fixed tilt error d with gyro bias error r e_z x d and accel bias
// error g d stays consistent with every measurement; measured on the circle: 28 % residual error in
// the y biases after 180 s.) Bound: the final estimate within 3 % (gyro) and 5 % (accel) of the
// injected value on every axis (measured: 0.3 % and 1 %).
TEST(EskfAccuracy, LearnsInjectedBiases) {
  Scenario sc;
  sc.trajectory.path = Path::kFigureEight;
  sc.trajectory.start_s = 2.0;
  sc.setup.gyro_bias_rad_s = Vec3d(0.5, -0.4, 0.3) * kDegToRad;  // ICM-42688-P: +-0.5 dps class
  sc.setup.accel_bias_m_s2 = Vec3d(0.15, -0.1, 0.12);            // ~15 mg
  sc.seed = 15;
  Eskf eskf;
  const Scored r = fly(sc, 90.0, 30.0, eskf);
  ASSERT_TRUE(r.aligned);
  const Vec3f bg = eskf.state().gyro_bias_rad_s;
  const Vec3f ba = eskf.state().accel_bias_m_s2;
  std::printf("gyro bias true (%.5f %.5f %.5f) est (%.5f %.5f %.5f) rad/s\n", sc.setup.gyro_bias_rad_s(0),
              sc.setup.gyro_bias_rad_s(1), sc.setup.gyro_bias_rad_s(2), static_cast<double>(bg(0)),
              static_cast<double>(bg(1)), static_cast<double>(bg(2)));
  std::printf("accel bias true (%.4f %.4f %.4f) est (%.4f %.4f %.4f) m/s^2; roll %.3f pitch %.3f deg RMS\n",
              sc.setup.accel_bias_m_s2(0), sc.setup.accel_bias_m_s2(1), sc.setup.accel_bias_m_s2(2),
              static_cast<double>(ba(0)), static_cast<double>(ba(1)), static_cast<double>(ba(2)), r.errors.roll_deg(),
              r.errors.pitch_deg());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(static_cast<double>(bg(i)), sc.setup.gyro_bias_rad_s(i), 0.03 * std::abs(sc.setup.gyro_bias_rad_s(i)))
        << "gyro axis " << i;
    EXPECT_NEAR(static_cast<double>(ba(i)), sc.setup.accel_bias_m_s2(i), 0.05 * std::abs(sc.setup.accel_bias_m_s2(i)))
        << "accel axis " << i;
  }
  EXPECT_LE(r.errors.roll_deg(), 0.5);
  EXPECT_LE(r.errors.pitch_deg(), 0.5);
}

}  // namespace
}  // namespace windhover::estimation::test
