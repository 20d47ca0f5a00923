#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/control/attitude_reference.hpp"
#include "firmware/control/command_filter.hpp"
#include "firmware/control/euler_kinematics.hpp"

namespace windhover::control {
namespace {

TEST(AttitudeReference, InversionRoundTripsForAnyYaw) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> tilt(-0.6F, 0.6F);
  std::uniform_real_distribution<float> yaw(-3.1F, 3.1F);
  for (int i = 0; i < 2000; ++i) {
    const float phi = tilt(rng);
    const float theta = tilt(rng);
    const float psi = yaw(rng);
    const ThrustDirection dir = thrust_direction(phi, theta, psi);
    const TiltDemand back = attitude_from_horizontal(dir.b5, dir.b6, psi, 1.4F);
    EXPECT_FALSE(back.tilt_limited);
    EXPECT_NEAR(back.roll_rad, phi, 2e-5F);
    EXPECT_NEAR(back.pitch_rad, theta, 2e-5F);
  }
}

TEST(AttitudeReference, TiltLimitBoundsTheTotalTiltAndKeepsDirection) {
  const float tilt_max = 0.5F;
  const TiltDemand d = attitude_from_horizontal(3.0F, -4.0F, 0.7F, tilt_max);
  EXPECT_TRUE(d.tilt_limited);
  const ThrustDirection dir = thrust_direction(d.roll_rad, d.pitch_rad, 0.7F);
  EXPECT_NEAR(std::acos(dir.b4), tilt_max, 1e-4F);                          // total tilt = the limit
  EXPECT_NEAR(std::atan2(dir.b6, dir.b5), std::atan2(-4.0F, 3.0F), 1e-4F);  // same direction
}

TEST(CommandFilter, StepResponseIsExactlyCriticallyDamped) {
  constexpr float kW = 20.0F;
  constexpr float kDt = 1e-3F;
  CommandFilter f;
  f.configure(kW, kDt);
  f.reset(0.0F);
  float previous_pos = 0.0F;
  for (int k = 1; k <= 500; ++k) {
    const FilteredReference r = f.update(1.0F);
    const float t = static_cast<float>(k) * kDt;
    const float expected = 1.0F - (1.0F + kW * t) * std::exp(-kW * t);  // x(t) for zeta = 1
    EXPECT_NEAR(r.pos, expected, 1e-5F) << k;
    EXPECT_NEAR(r.vel, kW * kW * t * std::exp(-kW * t), 1e-3F) << k;
    EXPECT_GE(r.pos, previous_pos);  // monotone: no overshoot
    EXPECT_LE(r.pos, 1.0F + 1e-6F);
    previous_pos = r.pos;
  }
}

TEST(CommandFilter, StableAtAnyStep) {
  CommandFilter f;
  f.configure(5000.0F, 1e-2F);  // w*dt = 50
  f.reset(0.0F);
  FilteredReference r{};
  for (int k = 0; k < 100; ++k) {
    r = f.update(1.0F);
  }
  EXPECT_NEAR(r.pos, 1.0F, 1e-6F);
  EXPECT_NEAR(r.vel, 0.0F, 1e-3F);
}

TEST(EulerKinematics, BodyAndEulerRatesRoundTrip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> angle(-1.0F, 1.0F);
  std::uniform_real_distribution<float> rate(-3.0F, 3.0F);
  for (int i = 0; i < 1000; ++i) {
    const Vec3f att(angle(rng), angle(rng), 3.0F * angle(rng));
    const Vec3f body(rate(rng), rate(rng), rate(rng));
    const Vec3f back = body_rates_from_euler_rates(att, euler_rates_from_body_rates(att, body));
    EXPECT_TRUE(back.isApprox(body, 1e-4F)) << back.transpose() << " vs " << body.transpose();
  }
}

TEST(EulerKinematics, WrapPiKeepsAnglesInRange) {
  EXPECT_NEAR(wrap_pi(3.5F), 3.5F - 6.2831853F, 1e-5F);
  EXPECT_NEAR(wrap_pi(-3.5F), -3.5F + 6.2831853F, 1e-5F);
  EXPECT_NEAR(wrap_pi(0.3F), 0.3F, 1e-6F);
  EXPECT_NEAR(wrap_pi(20.0F), 20.0F - 3.0F * 6.2831853F, 1e-4F);
}

}  // namespace
}  // namespace windhover::control
