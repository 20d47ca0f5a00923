#include "firmware/control/disturbance_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "scalar_plant.hpp"

namespace windhover::control {
namespace {

constexpr float kJ = 7.5e-3F;  // kg*m^2, OS4 roll inertia
constexpr float kB = 15.0F;    // the paper's b

// Time for F_hat to reach 1 - 1/e of a constant disturbance switched on at t = 0.
float time_to_63_percent(float dt_s, float j, float b) {
  DisturbanceObserver dob;
  dob.configure(b, j, dt_s);
  testing::ScalarPlant plant{static_cast<double>(j)};
  constexpr double kF = 0.2;  // N*m
  dob.update(static_cast<float>(plant.v), 0.0F);
  for (int k = 1; k < 1000000; ++k) {
    const double u = 0.05 * std::sin(0.37 * k * static_cast<double>(dt_s));  // some known input
    plant.step(u, kF, static_cast<double>(dt_s));
    const float estimate = dob.update(static_cast<float>(plant.v), static_cast<float>(u));
    if (estimate >= static_cast<float>(kF * (1.0 - std::exp(-1.0)))) {
      return static_cast<float>(k) * dt_s;
    }
  }
  return -1.0F;
}

TEST(DisturbanceObserver, ConvergesToConstantTorqueWithTimeConstantJOverB) {
  const float tau_s = kJ / kB;  // 0.5 ms
  const float measured = time_to_63_percent(1e-5F, kJ, kB);
  EXPECT_NEAR(measured, tau_s, 0.05F * tau_s);
}

TEST(DisturbanceObserver, TimeConstantHoldsForTranslationalChannel) {
  const float mass = 1.5F;
  const float tau_s = mass / kB;  // 0.1 s
  EXPECT_NEAR(time_to_63_percent(1e-3F, mass, kB), tau_s, 0.05F * tau_s);
}

// The paper's observer, dZ = -(b/J)*(Z + b*v) - (b/J)*f, by forward Euler: the discretization
// docs/equations.md section 2 warns about.
struct ForwardEulerObserver {
  float b;
  float j;
  float dt;
  float z{0.0F};
  float estimate(float v) const { return z + b * v; }
  void step(float v, float known) { z += dt * (-(b / j) * (z + b * v) - (b / j) * known); }
};

TEST(DisturbanceObserver, StableWhereForwardEulerDiverges) {
  constexpr float kDt = 1e-3F;      // 1 kHz
  constexpr float kJSmall = 5e-3F;  // w_d*dt = b*dt/J = 3 > 2
  ASSERT_GT(kB * kDt / kJSmall, 2.0F);
  DisturbanceObserver exact;
  exact.configure(kB, kJSmall, kDt);
  ForwardEulerObserver euler{kB, kJSmall, kDt};
  euler.z = -kB * 0.0F;
  testing::ScalarPlant plant{static_cast<double>(kJSmall)};
  constexpr double kF = 0.1;
  exact.update(0.0F, 0.0F);
  float euler_estimate = 0.0F;
  for (int k = 0; k < 200; ++k) {
    euler.step(static_cast<float>(plant.v), 0.0F);
    plant.step(0.0, kF, static_cast<double>(kDt));
    exact.update(static_cast<float>(plant.v), 0.0F);
    euler_estimate = euler.estimate(static_cast<float>(plant.v));
  }
  EXPECT_NEAR(exact.estimate(), static_cast<float>(kF), 1e-4F);
  EXPECT_TRUE(!std::isfinite(euler_estimate) || std::fabs(euler_estimate) > 1e6F) << euler_estimate;
}

TEST(DisturbanceObserver, CommandedInsteadOfAppliedInputReadsSaturationAsDisturbance) {
  // The mixer clips a 0.5 N*m demand to 0.3 N*m; the true disturbance is zero.
  constexpr float kDt = 1e-3F;
  DisturbanceObserver fed_applied;
  DisturbanceObserver fed_commanded;
  fed_applied.configure(kB, kJ, kDt);
  fed_commanded.configure(kB, kJ, kDt);
  testing::ScalarPlant plant{static_cast<double>(kJ)};
  fed_applied.update(0.0F, 0.0F);
  fed_commanded.update(0.0F, 0.0F);
  for (int k = 0; k < 100; ++k) {
    plant.step(0.3, 0.0, static_cast<double>(kDt));
    fed_applied.update(static_cast<float>(plant.v), 0.3F);
    fed_commanded.update(static_cast<float>(plant.v), 0.5F);
  }
  EXPECT_NEAR(fed_applied.estimate(), 0.0F, 1e-3F);
  EXPECT_NEAR(fed_commanded.estimate(), -0.2F, 1e-3F);
}

TEST(DisturbanceObserver, ResetForgetsHistory) {
  DisturbanceObserver dob;
  dob.configure(kB, kJ, 1e-3F);
  dob.update(0.0F, 0.0F);
  dob.update(1.0F, 0.0F);
  ASSERT_NE(dob.estimate(), 0.0F);
  dob.reset();
  EXPECT_EQ(dob.estimate(), 0.0F);
  EXPECT_EQ(dob.update(5.0F, 0.0F), 0.0F);  // first sample after reset only records v
}

}  // namespace
}  // namespace windhover::control
