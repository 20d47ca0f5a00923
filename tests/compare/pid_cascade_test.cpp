// control::PidCascade on its own: signs of each loop, the anti-windup of the rate and vertical
// velocity integrators, the tilt limit, tilt compensation of the thrust and the configuration check.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/pid_cascade.hpp"
#include "tests/plant/test_vehicles.hpp"

namespace windhover::control {
namespace {

constexpr float kRate_hz = 1000.0F;
constexpr float kG = 9.81F;

// The OS4 of sil/config/airframes/os4.json (Bouabdallah 2007), as the controller holds it.
VehicleParams<float> os4() { return sil::test::os4_params().cast<float>(); }

// The gains of sil/config/pid/os4.json.
PidConfig gains() {
  PidConfig c;
  c.position_p_xy = 0.8239F;
  c.position_p_z = 1.2032F;
  c.velocity_p_xy = 4.5F;
  c.velocity_i_xy = 1.0923F;
  c.velocity_d_xy = 0.0F;
  c.velocity_p_z = 7.0F;
  c.velocity_i_z = 2.0779F;
  c.attitude_p_roll = 6.2135F;
  c.attitude_p_pitch = 6.2135F;
  c.attitude_p_yaw = 2.9422F;
  c.rate[0] = RateAxisGains{48.0F, 25.75F, 0.0F, 0.0F, 39.46F};
  c.rate[1] = c.rate[0];
  c.rate[2] = RateAxisGains{19.0F, 5.098F, 0.0F, 0.0F, 4.743F};
  return c;
}

PidCascade configured(const PidConfig& c = gains()) {
  PidCascade pid;
  const ConfigIssue issue = pid.configure(os4(), c, kRate_hz);
  EXPECT_TRUE(issue.ok()) << issue.key;
  return pid;
}

// Hovering at (0, 0, 1.5) m, level, with the setpoint right there.
VehicleState hovering() {
  VehicleState s;
  s.position_m = Vec3f(0.0F, 0.0F, 1.5F);
  return s;
}

Setpoint hold_here() {
  Setpoint sp;
  sp.z.pos = 1.5F;
  return sp;
}

float tilt_of(const Vec3f& euler) { return std::acos(std::cos(euler(0)) * std::cos(euler(1))); }

TEST(PidCascade, HoversOnItsWeightWithNoTorque) {
  PidCascade pid = configured();
  const CascadeOutput& out = pid.step(hovering(), hold_here());
  EXPECT_NEAR(out.demand.thrust_N, 0.65F * kG, 1e-4F);
  EXPECT_NEAR(out.demand.roll_Nm, 0.0F, 1e-7F);
  EXPECT_NEAR(out.demand.pitch_Nm, 0.0F, 1e-7F);
  EXPECT_NEAR(out.demand.yaw_Nm, 0.0F, 1e-7F);
  EXPECT_FALSE(out.mixer.saturation.any());
}

// Rate loop: a body rate that is not wanted gets a torque against it, on each axis.
TEST(PidCascade, RateLoopTorqueOpposesAnUnwantedBodyRate) {
  for (int axis = 0; axis < 3; ++axis) {
    PidCascade pid = configured();
    VehicleState s = hovering();
    s.body_rate_rad_s(axis) = 0.5F;
    const CascadeOutput& out = pid.step(s, hold_here());
    const float torque[3] = {out.demand.roll_Nm, out.demand.pitch_Nm, out.demand.yaw_Nm};
    EXPECT_LT(torque[axis], 0.0F) << "axis " << axis;
    // P on the rate error, nothing else yet: J * P * (0 - 0.5).
    const float j = axis == 2 ? 1.3e-2F : 7.5e-3F;
    const float p = axis == 2 ? 19.0F : 48.0F;
    EXPECT_NEAR(torque[axis], -j * p * 0.5F, 1e-5F) << "axis " << axis;
  }
}

// Attitude loop: rolled right (positive roll) with the setpoint level, it commands a negative
// roll rate and so a negative roll torque.
TEST(PidCascade, AttitudeErrorCommandsARateTowardsTheSetpoint) {
  PidCascade pid = configured();
  VehicleState s = hovering();
  s.attitude_rad(0) = 0.2F;
  const CascadeOutput& out = pid.step(s, hold_here());
  EXPECT_LT(pid.status().rate_setpoint_rad_s(0), 0.0F);
  EXPECT_NEAR(pid.status().rate_setpoint_rad_s(0), -6.2135F * 0.2F, 0.01F);  // 2*sin(0.1)*P ~ 0.2*P
  EXPECT_LT(out.demand.roll_Nm, 0.0F);
}

// A position error along +x tilts the thrust towards +x: positive pitch (body z towards +x).
TEST(PidCascade, PositionErrorTiltsTheThrustTowardsTheSetpoint) {
  PidCascade pid = configured();
  Setpoint sp = hold_here();
  sp.x.pos = 0.5F;
  (void)pid.step(hovering(), sp);
  EXPECT_GT(pid.status().thrust_setpoint_N(0), 0.0F);
  EXPECT_GT(pid.status().attitude_setpoint_rad(1), 0.0F);
  EXPECT_NEAR(pid.status().attitude_setpoint_rad(0), 0.0F, 1e-6F);
}

// Thrust from the vertical demand with tilt compensation: a feed-forward horizontal acceleration
// of g*tan(0.3) tilts the body by 0.3 rad and the collective grows to m*g/cos(0.3).
TEST(PidCascade, CollectiveIsTiltCompensated) {
  PidCascade pid = configured();
  Setpoint sp = hold_here();
  sp.x.acc = kG * std::tan(0.3F);
  const CascadeOutput& out = pid.step(hovering(), sp);
  EXPECT_NEAR(pid.status().attitude_setpoint_rad(1), 0.3F, 1e-5F);
  EXPECT_NEAR(out.demand.thrust_N, 0.65F * kG / std::cos(0.3F), 1e-4F);
  EXPECT_NEAR(pid.status().thrust_setpoint_N(2), 0.65F * kG, 1e-4F);  // the vertical part stays the weight
}

TEST(PidCascade, TiltIsLimitedToTiltMax) {
  PidConfig c = gains();
  c.tilt_max_rad = 0.5F;
  PidCascade pid = configured(c);
  Setpoint sp = hold_here();
  sp.x.pos = 100.0F;
  sp.y.pos = -60.0F;
  for (int k = 0; k < 50; ++k) {
    (void)pid.step(hovering(), sp);
    EXPECT_TRUE(pid.status().tilt_limited);
    EXPECT_LE(tilt_of(pid.status().attitude_setpoint_rad), 0.5F + 1e-5F);
  }
  EXPECT_NEAR(tilt_of(pid.status().attitude_setpoint_rad), 0.5F, 1e-4F);
  // With a wider limit the same demand tilts further (there the thrust limit cuts it, not the tilt limit).
  c.tilt_max_rad = 1.4F;
  PidCascade wide = configured(c);
  (void)wide.step(hovering(), sp);
  EXPECT_FALSE(wide.status().tilt_limited);
  EXPECT_GT(tilt_of(wide.status().attitude_setpoint_rad), 0.6F);
}

TEST(PidCascade, LimitTiltRotatesOntoTheConeAndKeepsTheHeading) {
  bool limited = false;
  const Vec3f z = limit_tilt(Vec3f(1.0F, 1.0F, 0.2F).normalized(), 0.4F, &limited);
  EXPECT_TRUE(limited);
  EXPECT_NEAR(z.norm(), 1.0F, 1e-6F);
  EXPECT_NEAR(std::acos(z(2)), 0.4F, 1e-5F);
  EXPECT_NEAR(z(0), z(1), 1e-6F);  // same horizontal direction
  const Vec3f small = limit_tilt(Vec3f(0.1F, 0.0F, 1.0F).normalized(), 0.4F, &limited);
  EXPECT_FALSE(limited);
  EXPECT_NEAR(small(0), Vec3f(0.1F, 0.0F, 1.0F).normalized()(0), 1e-7F);
}

// PX4's allocator feedback: while the mixer cannot give more roll torque, the roll rate integrator
// does not integrate a positive error further; with ideal actuators the same error does wind it up.
TEST(PidCascade, RateIntegratorHoldsWhileTheMixerSaturatesThatAxis) {
  VehicleState s = hovering();
  s.body_rate_rad_s(0) = -3.0F;  // wants +3 rad/s: 48*3*7.5e-3 = 1.08 N m, the OS4 has 0.99 at most
  PidConfig c = gains();
  PidCascade saturating = configured(c);
  c.ideal_actuators = true;
  PidCascade ideal = configured(c);
  float after_first = 0.0F;
  for (int k = 0; k < 200; ++k) {
    const CascadeOutput& out = saturating.step(s, hold_here());
    (void)ideal.step(s, hold_here());
    ASSERT_TRUE(out.mixer.saturation.roll);
    ASSERT_LT(out.mixer.achieved.roll_Nm, out.demand.roll_Nm);
    if (k == 0) {
      after_first = saturating.status().rate_integral_rad_s2(0);  // step 0 knows of no saturation yet
    } else {
      EXPECT_TRUE(saturating.status().rate_integral_held[0]);
    }
  }
  EXPECT_FLOAT_EQ(saturating.status().rate_integral_rad_s2(0), after_first);
  EXPECT_GT(ideal.status().rate_integral_rad_s2(0), 10.0F * after_first);
  EXPECT_FALSE(ideal.status().rate_integral_held[0]);
}

// The rate integrator is clamped to its limit even without saturation.
TEST(PidCascade, RateIntegratorStaysWithinItsLimit) {
  PidConfig c = gains();
  c.ideal_actuators = true;
  PidCascade pid = configured(c);
  VehicleState s = hovering();
  s.body_rate_rad_s(2) = -1.0F;
  for (int k = 0; k < 5000; ++k) {
    (void)pid.step(s, hold_here());
  }
  EXPECT_FLOAT_EQ(pid.status().rate_integral_rad_s2(2), 4.743F);
}

// Vertical anti-windup: asking to climb beyond what full thrust gives does not wind the vertical
// velocity integrator up; a modest climb demand does integrate.
TEST(PidCascade, VerticalVelocityIntegratorHoldsAtFullThrust) {
  PidCascade pid = configured();
  Setpoint far_up = hold_here();
  far_up.z.pos = 100.0F;  // v_sp clamped to 3 m/s up: a_sp = 7*3 = 21 m/s^2
  VehicleState s = hovering();
  for (int k = 0; k < 500; ++k) {
    (void)pid.step(s, far_up);
    EXPECT_TRUE(pid.status().velocity_z_integral_held);
  }
  EXPECT_FLOAT_EQ(pid.status().velocity_integral_m_s2(2), 0.0F);

  PidCascade modest = configured();
  Setpoint a_bit_up = hold_here();
  a_bit_up.z.pos = 1.6F;
  for (int k = 0; k < 500; ++k) {
    (void)modest.step(s, a_bit_up);
    EXPECT_FALSE(modest.status().velocity_z_integral_held);
  }
  EXPECT_GT(modest.status().velocity_integral_m_s2(2), 0.1F);
}

TEST(PidCascade, ResetForgetsIntegratorsAndSaturation) {
  PidCascade pid = configured();
  VehicleState s = hovering();
  s.body_rate_rad_s(0) = -3.0F;
  for (int k = 0; k < 10; ++k) {
    (void)pid.step(s, hold_here());
  }
  pid.reset();
  EXPECT_EQ(pid.status().rate_integral_rad_s2, Vec3f::Zero());
  EXPECT_FALSE(pid.output().mixer.saturation.any());
  const CascadeOutput& out = pid.step(hovering(), hold_here());
  EXPECT_NEAR(out.demand.roll_Nm, 0.0F, 1e-7F);
}

TEST(PidCascade, ConfigureNamesTheRejectedKey) {
  PidConfig c = gains();
  c.thrust_min_ratio = 0.5F;
  c.thrust_max_ratio = 0.4F;
  PidCascade pid;
  ConfigIssue issue = pid.configure(os4(), c, kRate_hz);
  EXPECT_STREQ(issue.key, "thrust.min_ratio");
  c = gains();
  c.rate[1].p = -1.0F;
  issue = pid.configure(os4(), c, kRate_hz);
  EXPECT_STREQ(issue.key, "rate.pitch.p");
  issue = pid.configure(os4(), gains(), 5.0F);
  EXPECT_STREQ(issue.key, "control_rate_hz");
}

TEST(PidCascadeAttitude, EulerQuaternionRoundTrip) {
  const Vec3f euler(0.3F, -0.2F, 2.5F);
  const Vec3f back = euler_from_quaternion(quaternion_from_euler(euler));
  EXPECT_NEAR(back(0), euler(0), 1e-5F);
  EXPECT_NEAR(back(1), euler(1), 1e-5F);
  EXPECT_NEAR(back(2), euler(2), 1e-5F);
  // R*e_z is (B5, B6, B4) of eq. 7.
  const Vec3f z = quaternion_from_euler(euler) * Vec3f::UnitZ();
  const float b4 = std::cos(0.3F) * std::cos(-0.2F);
  EXPECT_NEAR(z(2), b4, 1e-6F);
}

TEST(PidCascadeAttitude, AttitudeFromBodyZKeepsTheYaw) {
  const Vec3f body_z = Vec3f(0.2F, -0.1F, 1.0F).normalized();
  const Eigen::Quaternionf q = attitude_from_body_z(body_z, 1.0F);
  EXPECT_NEAR((q * Vec3f::UnitZ() - body_z).norm(), 0.0F, 1e-6F);
  const Eigen::Quaternionf level = attitude_from_body_z(Vec3f::UnitZ(), 1.0F);
  EXPECT_NEAR(euler_from_quaternion(level)(2), 1.0F, 1e-6F);
}

}  // namespace
}  // namespace windhover::control
