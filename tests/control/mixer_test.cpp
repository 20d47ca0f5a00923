#include "firmware/control/mixer.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_params.hpp"

namespace windhover::control {
namespace {

constexpr float kTorqueTol = 1e-4F;  // N*m, float rounding of B*B^-1 at these magnitudes
constexpr float kThrustTol = 1e-3F;  // N

class MixerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    params_ = testing::os4_params();
    mixer_.configure(params_, MixerPriority::kAttitudeFirst);
  }
  [[nodiscard]] float hover_thrust_N() const { return params_.mass_kg * params_.gravity_m_s2; }

  VehicleParams<float> params_;
  Mixer mixer_;
};

TEST_F(MixerTest, PlusFrameEffectivenessIsEq2) {
  const float lct = params_.arm_length_m * params_.thrust_coeff_N_s2;
  const float co = params_.torque_coeff_Nm_s2;
  const float ct = params_.thrust_coeff_N_s2;
  Mat4f eq2;
  eq2 << lct, 0, -lct, 0,  //
      0, lct, 0, -lct,     //
      co, -co, co, -co,    //
      ct, ct, ct, ct;
  EXPECT_TRUE(mixer_.effectiveness().isApprox(eq2, 1e-6F)) << mixer_.effectiveness();
  // The closed-form inverse of docs/equations.md section 1.
  EXPECT_NEAR(mixer_.allocation()(0, 0), 1.0F / (2.0F * lct), 1e-2F);
  EXPECT_NEAR(mixer_.allocation()(0, 2), 1.0F / (4.0F * co), 1.0F);
  EXPECT_NEAR(mixer_.allocation()(0, 3), 1.0F / (4.0F * ct), 1e-1F);
}

TEST_F(MixerTest, FeasibleWrenchRoundTripsWithoutSaturation) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> torque(-0.3F, 0.3F);
  std::uniform_real_distribution<float> yaw(-0.02F, 0.02F);
  std::uniform_real_distribution<float> thrust(0.7F, 1.3F);
  for (int i = 0; i < 1000; ++i) {
    const Wrench demand{torque(rng), torque(rng), yaw(rng), thrust(rng) * hover_thrust_N()};
    const MixerOutput out = mixer_.mix(demand);
    EXPECT_FALSE(out.saturation.any()) << i;
    EXPECT_NEAR(out.achieved.roll_Nm, demand.roll_Nm, kTorqueTol);
    EXPECT_NEAR(out.achieved.pitch_Nm, demand.pitch_Nm, kTorqueTol);
    EXPECT_NEAR(out.achieved.yaw_Nm, demand.yaw_Nm, kTorqueTol);
    EXPECT_NEAR(out.achieved.thrust_N, demand.thrust_N, kThrustTol);
    // The achieved wrench is exactly what the rotor speeds produce.
    const Wrench again = mixer_.wrench_from_rotor_speeds(out.rotor_speed_rad_s);
    EXPECT_NEAR(again.roll_Nm, out.achieved.roll_Nm, kTorqueTol);
    EXPECT_NEAR(again.thrust_N, out.achieved.thrust_N, kThrustTol);
  }
}

TEST_F(MixerTest, EveryRotorStaysInsideItsSpeedRange) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> torque(-20.0F, 20.0F);
  std::uniform_real_distribution<float> thrust(-50.0F, 100.0F);
  for (int i = 0; i < 1000; ++i) {
    const MixerOutput out = mixer_.mix({torque(rng), torque(rng), torque(rng), thrust(rng)});
    for (float w : out.rotor_speed_rad_s) {
      EXPECT_GE(w, params_.rotor_speed_min_rad_s - 1e-3F);
      EXPECT_LE(w, params_.rotor_speed_max_rad_s + 1e-3F);
    }
  }
}

TEST_F(MixerTest, AttitudeFirstGivesUpThrustBeforeTorque) {
  const Wrench demand{0.3F, -0.2F, 0.01F, 100.0F};  // far above the 20 N the rotors can give
  const MixerOutput out = mixer_.mix(demand);
  EXPECT_TRUE(out.saturation.thrust);
  EXPECT_FALSE(out.saturation.roll);
  EXPECT_FALSE(out.saturation.pitch);
  EXPECT_FALSE(out.saturation.yaw);
  EXPECT_NEAR(out.achieved.roll_Nm, demand.roll_Nm, kTorqueTol);
  EXPECT_NEAR(out.achieved.pitch_Nm, demand.pitch_Nm, kTorqueTol);
  EXPECT_NEAR(out.achieved.yaw_Nm, demand.yaw_Nm, kTorqueTol);
  EXPECT_LT(out.achieved.thrust_N, demand.thrust_N);
}

TEST_F(MixerTest, AttitudeFirstRaisesThrustAtIdleToKeepTorque) {
  const Wrench demand{0.2F, 0.0F, 0.0F, 0.0F};
  const MixerOutput out = mixer_.mix(demand);
  EXPECT_TRUE(out.saturation.thrust);
  EXPECT_FALSE(out.saturation.roll);
  EXPECT_NEAR(out.achieved.roll_Nm, 0.2F, kTorqueTol);
  EXPECT_GT(out.achieved.thrust_N, 0.0F);
}

TEST_F(MixerTest, YawGivesWayBeforeRollAndPitch) {
  const Wrench demand{0.4F, 0.0F, 0.5F, hover_thrust_N()};  // the yaw demand is far beyond reach
  const MixerOutput out = mixer_.mix(demand);
  EXPECT_TRUE(out.saturation.yaw);
  EXPECT_FALSE(out.saturation.roll);
  EXPECT_NEAR(out.achieved.roll_Nm, demand.roll_Nm, kTorqueTol);
  EXPECT_GT(out.achieved.yaw_Nm, 0.0F);
  EXPECT_LT(out.achieved.yaw_Nm, demand.yaw_Nm);
}

TEST_F(MixerTest, RollAndPitchBeyondRangeScaleTogetherKeepingDirection) {
  const Wrench demand{30.0F, -15.0F, 0.0F, hover_thrust_N()};
  const MixerOutput out = mixer_.mix(demand);
  EXPECT_TRUE(out.saturation.roll);
  EXPECT_TRUE(out.saturation.pitch);
  EXPECT_NEAR(out.achieved.roll_Nm / out.achieved.pitch_Nm, -2.0F, 1e-3F);
}

TEST_F(MixerTest, ThrustFirstKeepsCollectiveAndScalesTorques) {
  mixer_.configure(params_, MixerPriority::kThrustFirst);
  const Wrench demand{0.0F, 1.2F, 0.0F, 0.4F * 4.0F * params_.thrust_coeff_N_s2 * 400.0F * 400.0F};
  const MixerOutput out = mixer_.mix(demand);
  EXPECT_FALSE(out.saturation.thrust);
  EXPECT_TRUE(out.saturation.pitch);
  EXPECT_NEAR(out.achieved.thrust_N, demand.thrust_N, kThrustTol);
  EXPECT_LT(out.achieved.pitch_Nm, demand.pitch_Nm);
  EXPECT_GT(out.achieved.pitch_Nm, 0.0F);
}

TEST_F(MixerTest, XFrameRoundTripsAndMatchesItsGeometry) {
  params_.frame = FrameType::kX;
  mixer_.configure(params_, MixerPriority::kAttitudeFirst);
  // Rotor 1 alone (front-left): positive roll (left side up) and negative pitch (nose up is +pitch
  // about +y... front rotor lifts the nose: torque about +y is -x*F < 0).
  const Wrench one = mixer_.wrench_from_rotor_speeds({300.0F, 0.0F, 0.0F, 0.0F});
  EXPECT_GT(one.roll_Nm, 0.0F);
  EXPECT_LT(one.pitch_Nm, 0.0F);
  EXPECT_GT(one.yaw_Nm, 0.0F);
  const Wrench demand{0.1F, -0.15F, 0.005F, hover_thrust_N()};
  const MixerOutput out = mixer_.mix(demand);
  EXPECT_FALSE(out.saturation.any());
  EXPECT_NEAR(out.achieved.roll_Nm, demand.roll_Nm, kTorqueTol);
  EXPECT_NEAR(out.achieved.pitch_Nm, demand.pitch_Nm, kTorqueTol);
}

TEST(NetRotorSpeed, FollowsTheSpinPattern) {
  EXPECT_FLOAT_EQ(net_rotor_speed_rad_s({100.0F, 90.0F, 110.0F, 80.0F}), 40.0F);
}

}  // namespace
}  // namespace windhover::control
