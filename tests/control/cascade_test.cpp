#include "firmware/control/cascade.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "firmware/control/vehicle_params_check.hpp"
#include "test_params.hpp"

namespace windhover::control {
namespace {

struct KeyCollector {
  std::vector<std::string>* keys;
  void operator()(const char* k, float& /*v*/, double /*min*/, double /*max*/) const { keys->emplace_back(k); }
  template <typename E, std::size_t N>
  void operator()(const char* k, E& /*v*/, const std::array<const char*, N>& /*names*/) const {
    keys->emplace_back(k);
  }
  void operator()(const char* k, bool& /*v*/) const { keys->emplace_back(k); }
};

ControllerConfig hover_gains() {
  ControllerConfig c;
  for (auto& g : c.channel) {
    g.theta0_ratio = 1.0F;
    g.eta0 = 0.0F;
  }
  return c;
}

TEST(CascadeConfig, OutOfRangeGainNamesTheKeyAndTheRange) {
  ControllerConfig c;
  c.channel[kPitch].c1 = -1.0F;
  const ConfigIssue issue = validate(c);
  ASSERT_FALSE(issue.ok());
  EXPECT_EQ(std::string(issue.key), "pitch.c1");
  EXPECT_EQ(issue.value, -1.0);
  EXPECT_EQ(issue.min, 0.0);
  EXPECT_EQ(issue.max, 1e4);
}

TEST(CascadeConfig, NanGainIsRejected) {
  ControllerConfig c;
  c.observer.gain_b[kY] = NAN;
  const ConfigIssue issue = validate(c);
  ASSERT_FALSE(issue.ok());
  EXPECT_EQ(std::string(issue.key), "observer.b.y");
}

TEST(CascadeConfig, InconsistentBoundsNameTheKey) {
  ControllerConfig c;
  c.channel[kRoll].adaptation.theta_min_ratio = 3.0F;
  c.channel[kRoll].adaptation.theta_max_ratio = 2.0F;
  const ConfigIssue issue = validate(c);
  ASSERT_FALSE(issue.ok());
  EXPECT_EQ(std::string(issue.key), "roll.adaptation.theta_min_ratio");
  ASSERT_NE(issue.reason, nullptr);
}

TEST(CascadeConfig, EveryKeyIsUniqueAndDotted) {
  ControllerConfig c;
  std::vector<std::string> keys;
  for_each_controller_field(c, KeyCollector{&keys});
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(std::adjacent_find(keys.begin(), keys.end()), keys.end());
  EXPECT_EQ(keys.size(), 6U * 17U + 1U + 6U + 6U);
  EXPECT_TRUE(std::binary_search(keys.begin(), keys.end(), "yaw.adaptation.leakage_per_s"));
}

TEST(CascadeConfig, BadAirframeValueNamesTheKey) {
  VehicleParams<float> p = testing::os4_params();
  p.mass_kg = 200.0F;
  Cascade cascade;
  const ConfigIssue issue = cascade.configure(p, ControllerConfig{}, 1000.0F);
  ASSERT_FALSE(issue.ok());
  EXPECT_EQ(std::string(issue.key), "mass_kg");
  EXPECT_EQ(issue.max, 50.0);
}

TEST(CascadeConfig, AirframeThatCannotHoverIsRejected) {
  VehicleParams<float> p = testing::os4_params();
  p.rotor_speed_max_rad_s = 200.0F;  // 4 * 3.13e-5 * 200^2 = 5 N < 1.3 * 6.4 N
  p.motor_ke_V_s_rad = 0.05F;
  const ConfigIssue issue = validate(p);
  ASSERT_FALSE(issue.ok());
  EXPECT_EQ(std::string(issue.key), "rotor_speed_max_rad_s");
}

TEST(CascadeConfig, RateOutsideItsRangeIsRejected) {
  Cascade cascade;
  const ConfigIssue issue = cascade.configure(testing::os4_params(), ControllerConfig{}, 5.0F);
  ASSERT_FALSE(issue.ok());
  EXPECT_EQ(std::string(issue.key), "control_rate_hz");
}

TEST(Cascade, HoldsHoverAtEquilibriumWithNominalEstimates) {
  const VehicleParams<float> p = testing::os4_params();
  Cascade cascade;
  ASSERT_TRUE(cascade.configure(p, hover_gains(), 1000.0F).ok());
  VehicleState state;
  state.position_m = Vec3f(1.0F, -2.0F, 1.5F);
  Setpoint sp;
  sp.x.pos = 1.0F;
  sp.y.pos = -2.0F;
  sp.z.pos = 1.5F;
  CascadeOutput out;
  for (int i = 0; i < 10; ++i) {
    out = cascade.step(state, sp);
  }
  const float hover_N = p.mass_kg * p.gravity_m_s2;
  EXPECT_NEAR(out.demand.thrust_N, hover_N, 1e-4F);
  EXPECT_NEAR(out.demand.roll_Nm, 0.0F, 1e-6F);
  EXPECT_NEAR(out.demand.pitch_Nm, 0.0F, 1e-6F);
  EXPECT_NEAR(out.demand.yaw_Nm, 0.0F, 1e-6F);
  const float hover_speed = std::sqrt(hover_N / (4.0F * p.thrust_coeff_N_s2));
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(out.mixer.rotor_speed_rad_s[i], hover_speed, 0.01F);
    EXPECT_EQ(out.esc_raw[i], out.esc_raw[0]);
  }
  EXPECT_FALSE(out.mixer.saturation.any());
  for (float f : cascade.status().disturbance_estimate) {
    EXPECT_NEAR(f, 0.0F, 1e-3F);  // nothing moves, so the observers see no disturbance
  }
}

TEST(Cascade, PositionErrorTiltsTowardsTheTarget) {
  const VehicleParams<float> p = testing::os4_params();
  ControllerConfig c = hover_gains();
  Cascade cascade;
  ASSERT_TRUE(cascade.configure(p, c, 1000.0F).ok());
  VehicleState state;
  Setpoint sp;
  sp.x.pos = 1.0F;  // target ahead (+x): pitch forward, positive theta (B5 = sin(theta) > 0)
  sp.y.pos = 1.0F;  // target left (+y): roll negative (B6 = -sin(phi) > 0)
  for (int i = 0; i < 200; ++i) {
    cascade.step(state, sp);
  }
  EXPECT_GT(cascade.status().attitude_ref_rad(1), 0.01F);
  EXPECT_LT(cascade.status().attitude_ref_rad(0), -0.01F);
}

TEST(Cascade, ResetRestoresInitialEstimates) {
  Cascade cascade;
  ASSERT_TRUE(cascade.configure(testing::os4_params(), ControllerConfig{}, 1000.0F).ok());
  VehicleState state;
  state.position_m(2) = -1.0F;
  Setpoint sp;
  for (int i = 0; i < 50; ++i) {
    cascade.step(state, sp);
  }
  ASSERT_GT(cascade.status().channel[kZ].eta_hat, 5.0F);
  cascade.reset();
  cascade.step(state, sp);
  EXPECT_FLOAT_EQ(cascade.status().channel[kZ].eta_hat, 5.0F);
  EXPECT_FLOAT_EQ(cascade.status().channel[kZ].theta_hat, 0.0F);
  EXPECT_FLOAT_EQ(cascade.status().channel[kZ].integral, 0.0F);
}

}  // namespace
}  // namespace windhover::control
