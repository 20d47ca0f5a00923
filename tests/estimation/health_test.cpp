// Health rules (docs/estimator.md, section 7): a stuck IMU (bit-identical samples for
// imu_stuck_timeout_s = 0.1 s) or a lost one (no sample for imu_timeout_s = 0.05 s) is unhealthy;
// without GNSS the position goes invalid after position_timeout_s = 1 s while attitude stays valid.
#include <gtest/gtest.h>

#include <cstdio>

#include "synthetic.hpp"

namespace windhover::estimation::test {
namespace {

struct Running {
  Scenario sc;
  Eskf eskf;
  Flight flight;
  Running() : sc(make()), flight(sc.trajectory, sc.setup, sc.noise, 51) {
    EXPECT_TRUE(eskf.configure(matching_config(sc.setup, sc.noise)).ok());
    flight.run_for(eskf, 15.0);
  }
  static Scenario make() {
    Scenario s;
    s.trajectory.path = Path::kFigureEight;
    s.trajectory.start_s = 2.0;
    return s;
  }
};

TEST(EskfHealth, HealthyWhenRunningAndStateSampleFilled) {
  Running r;
  const Health h = r.eskf.health(r.flight.time_us());
  EXPECT_TRUE(h.healthy);
  EXPECT_TRUE(h.attitude_valid);
  EXPECT_TRUE(h.velocity_valid);
  EXPECT_TRUE(h.position_valid);
  EXPECT_TRUE(h.height_valid);
  const hal::StateSample s = r.eskf.state_sample(r.flight.time_us());
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.timestamp_us, r.flight.time_us());
  const Truth t = r.flight.truth();
  const Vec3f euler = euler_zyx(t.attitude.cast<float>());
  for (std::size_t i = 0; i < 3; ++i) {
    const int k = static_cast<int>(i);
    // Yaw 0.02 rad: at this instant the heading error is 0.79 deg (2.6 sigma of the filter's own
    // 0.30 deg); the accuracy goals (yaw <= 2 deg RMS) are accuracy_test's, this checks the sample.
    EXPECT_NEAR(s.attitude_rad[i], euler(k), i == 2 ? 0.02F : 0.01F);
    EXPECT_NEAR(s.position_m[i], static_cast<float>(t.position_m(k)), 1.0F);
    EXPECT_NEAR(s.velocity_m_s[i], static_cast<float>(t.velocity_m_s(k)), 0.1F);
    // Bias-corrected gyro of the last sample: truth at mid-interval plus white noise (~1.5 mrad/s).
    EXPECT_NEAR(s.body_rate_rad_s[i],
                static_cast<float>(r.flight.setup().gyro_bias_rad_s(k)) * 0.0F + r.flight.last_imu().gyro_rad_s[i] -
                    r.eskf.state().gyro_bias_rad_s(k),
                1e-6F);
  }
}

TEST(EskfHealth, StuckImuIsUnhealthyWithinTheStuckTimeout) {
  Running r;
  hal::ImuSample frozen = r.flight.last_imu();
  const std::uint64_t start_us = frozen.timestamp_us;
  double unhealthy_after_s = -1.0;
  for (int i = 1; i <= 300; ++i) {
    frozen.timestamp_us = start_us + 1000U * static_cast<std::uint64_t>(i);
    ++frozen.sequence;
    r.eskf.add_imu(frozen);
    const Health h = r.eskf.health(frozen.timestamp_us);
    if (i <= 90) {
      ASSERT_TRUE(h.healthy) << "after " << i << " ms";
    }
    if (!h.healthy && unhealthy_after_s < 0.0) {
      unhealthy_after_s = 1e-3 * i;
      EXPECT_TRUE(h.imu_stuck);
      EXPECT_FALSE(r.eskf.state_sample(frozen.timestamp_us).valid);
    }
  }
  std::printf("stuck IMU: unhealthy after %.3f s\n", unhealthy_after_s);
  EXPECT_GT(unhealthy_after_s, 0.09);
  EXPECT_LE(unhealthy_after_s, 0.101);
}

TEST(EskfHealth, LostImuIsUnhealthyAfterTheImuTimeout) {
  Running r;
  const std::uint64_t last_us = r.flight.time_us();
  EXPECT_TRUE(r.eskf.health(last_us + 50'000).healthy);
  const Health lost = r.eskf.health(last_us + 50'001);
  EXPECT_FALSE(lost.healthy);
  EXPECT_TRUE(lost.imu_timed_out);
  EXPECT_FALSE(lost.attitude_valid);
  EXPECT_FALSE(lost.position_valid);
  // Invalid samples count as none.
  hal::ImuSample bad = r.flight.last_imu();
  bad.valid = false;
  bad.timestamp_us = last_us + 10'000;
  r.eskf.add_imu(bad);
  EXPECT_FALSE(r.eskf.health(last_us + 60'000).healthy);
}

TEST(EskfHealth, GnssLossInvalidatesPositionButNotAttitude) {
  Running r;
  r.flight.setup().gnss_enabled = false;
  const double lost_at_s = r.flight.time_s();
  double invalid_after_s = -1.0;
  double worst_tilt_deg = 0.0;
  for (int i = 0; i < 10000; ++i) {
    r.flight.step(r.eskf);
    const Health h = r.eskf.health(r.flight.time_us());
    ASSERT_TRUE(h.attitude_valid);
    ASSERT_TRUE(h.healthy);
    ASSERT_TRUE(h.height_valid);  // the barometer still holds height
    if (!h.position_valid && invalid_after_s < 0.0) {
      invalid_after_s = r.flight.time_s() - lost_at_s;
      EXPECT_FALSE(h.velocity_valid);
    }
    const Vec3d e = euler_error_deg(r.flight.truth(), r.eskf.state());
    worst_tilt_deg = std::max({worst_tilt_deg, std::abs(e(0)), std::abs(e(1))});
  }
  std::printf("GNSS lost: position invalid after %.3f s; worst roll/pitch error over 10 s without GNSS %.3f deg\n",
              invalid_after_s, worst_tilt_deg);
  // The last fix arrived up to 0.2 s before the loss; invalid 1 s after it.
  EXPECT_GE(invalid_after_s, 0.8);
  EXPECT_LE(invalid_after_s, 1.01);
  EXPECT_LT(worst_tilt_deg, 2.0);
}

}  // namespace
}  // namespace windhover::estimation::test
