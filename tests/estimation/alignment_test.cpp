// Initial alignment at rest (docs/estimator.md, section 3).
#include <gtest/gtest.h>

#include <cstdio>

#include "synthetic.hpp"

namespace windhover::estimation::test {
namespace {

// Roll/pitch from the averaged accelerometer within 0.05 deg, yaw from the magnetometer within
// 0.5 deg, for several tilted poses; "aligning" until align_duration_s of still samples.
TEST(EskfAlignment, LevelsAndFindsHeadingAtRest) {
  for (const double yaw_deg : {-150.0, 0.0, 30.0, 100.0}) {
    Scenario sc;
    sc.trajectory.static_roll_rad = 6.0 * kDegToRad;
    sc.trajectory.static_pitch_rad = -4.0 * kDegToRad;
    sc.trajectory.yaw0_rad = yaw_deg * kDegToRad;
    Eskf eskf;
    ASSERT_TRUE(eskf.configure(matching_config(sc.setup, sc.noise)).ok());
    Flight flight(sc.trajectory, sc.setup, sc.noise, 21);
    EXPECT_EQ(eskf.health(0).mode, Mode::kAligning);
    flight.run_for(eskf, 0.99);
    EXPECT_FALSE(eskf.aligned());
    EXPECT_FALSE(eskf.health(flight.time_us()).healthy);
    EXPECT_FALSE(eskf.state_sample(flight.time_us()).valid);
    flight.run_for(eskf, 0.02);
    ASSERT_TRUE(eskf.aligned());
    const Vec3d e = euler_error_deg(flight.truth(), eskf.state());
    std::printf("yaw %.0f deg: alignment error roll %.4f pitch %.4f yaw %.4f deg\n", yaw_deg, e(0), e(1), e(2));
    EXPECT_LT(std::abs(e(0)), 0.05);
    EXPECT_LT(std::abs(e(1)), 0.05);
    EXPECT_LT(std::abs(e(2)), 0.5);
    EXPECT_EQ(eskf.health(flight.time_us()).mode, Mode::kRunning);
  }
}

// Motion during alignment starts the average again: a vehicle picked up and turned at 0.5 rad/s
// aligns only once it has been still for align_duration_s.
TEST(EskfAlignment, RestartsWhenMoved) {
  Eskf eskf;
  EskfConfig config;
  ASSERT_TRUE(eskf.configure(config).ok());
  hal::ImuSample imu;
  imu.valid = true;
  imu.dt_s = 0.001F;
  hal::MagSample mag;
  mag.valid = true;
  mag.field_gauss = {0.2F, 0.0F, -0.45F};
  std::uint64_t t = 0;
  auto feed = [&](float rate_z, int n) {
    for (int i = 0; i < n; ++i) {
      t += 1000;
      imu.timestamp_us = t;
      imu.gyro_rad_s = {0.0F, 0.0F, rate_z + 1e-4F * static_cast<float>(i % 3)};
      imu.accel_m_s2 = {0.0F, 0.0F, 9.80665F};
      eskf.add_imu(imu);
      if (i % 20 == 0) {
        mag.timestamp_us = t;
        eskf.add_mag(mag);
      }
    }
  };
  feed(0.0F, 800);
  feed(0.5F, 100);  // moved
  EXPECT_FALSE(eskf.aligned());
  EXPECT_GE(eskf.health(t).align_restarts, 1U);
  // Motion is judged on the rate low-passed with tau = 0.05 s: after a 0.5 rad/s turn it reads
  // still (<= 0.05 rad/s) again ln(10) tau = 0.115 s after the turn ends, and 1 s of stillness
  // counts from there.
  feed(0.0F, 1000);
  EXPECT_FALSE(eskf.aligned());  // 1.0 s since the move, 0.885 s of it judged still
  feed(0.0F, 100);
  EXPECT_FALSE(eskf.aligned());  // 1.1 s: 0.985 s still
  feed(0.0F, 50);
  EXPECT_TRUE(eskf.aligned());  // 1.15 s: 1.035 s still
}

}  // namespace
}  // namespace windhover::estimation::test
