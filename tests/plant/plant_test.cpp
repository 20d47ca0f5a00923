// Rigid-body, kinematics and integration checks of the plant (both fidelities).
#include "sil/plant/plant.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/rotor_model.hpp"
#include "tests/plant/test_vehicles.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>

namespace windhover::sil {
namespace {

using control::FrameType;
using control::VehicleParams;

Eigen::Matrix3d body_to_world(const Eigen::Vector3d& e) {
  return (Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(e.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d inertia(const VehicleParams<double>& p) {
  return Eigen::Vector3d(p.inertia_x_kg_m2, p.inertia_y_kg_m2, p.inertia_z_kg_m2).asDiagonal();
}

const char* frame_name(FrameType f) { return f == FrameType::kPlus ? "plus" : "x"; }

ActuatorInput throttle_input(double t1, double t2, double t3, double t4) {
  ActuatorInput in;
  in.throttle = {t1, t2, t3, t4};
  return in;
}

// ---------------------------------------------------------------- equilibrium and free fall

TEST(PlantHover, NominalHoverWithWeightThrustHoldsTenSeconds) {
  const VehicleParams<double> p = test::os4_params();
  Plant plant(p, Fidelity::kNominal, 4);
  plant.reset(hover_state(p, Eigen::Vector3d(1.0, -2.0, 3.0), 0.4));
  const ActuatorInput in = hover_input(p);
  EXPECT_DOUBLE_EQ(in.wrench[3], p.mass_kg * p.gravity_m_s2);
  for (int k = 0; k < 10000; ++k) {
    plant.step(in, 1e-3);
  }
  const PlantState& s = plant.state();
  EXPECT_NEAR(s.time_s, 10.0, 1e-9);
  EXPECT_LT((s.position_m - Eigen::Vector3d(1.0, -2.0, 3.0)).norm(), 1e-9);
  EXPECT_LT(s.velocity_m_s.norm(), 1e-10);
  EXPECT_LT((s.attitude_rad - Eigen::Vector3d(0.0, 0.0, 0.4)).norm(), 1e-12);
}

class PlantFullHover : public ::testing::TestWithParam<FrameType> {};

TEST_P(PlantFullHover, HoverThrottleFromSteadyStateHelperHoldsTenSeconds) {
  VehicleParams<double> p = GetParam() == FrameType::kPlus ? test::os4_params() : test::iris_params();
  Plant plant(p, Fidelity::kFull, 2);
  plant.reset(hover_state(p, Eigen::Vector3d(0.0, 0.0, 5.0)));
  const ActuatorInput in = hover_input(p);
  EXPECT_GT(in.throttle[0], 0.3);
  EXPECT_LT(in.throttle[0], 0.8);
  for (int k = 0; k < 10000; ++k) {
    plant.step(in, 1e-3);
  }
  const PlantState& s = plant.state();
  EXPECT_LT((s.position_m - Eigen::Vector3d(0.0, 0.0, 5.0)).norm(), 1e-8);
  EXPECT_LT(s.velocity_m_s.norm(), 1e-9);
  EXPECT_LT(s.attitude_rad.norm(), 1e-10);
  EXPECT_LT(s.body_rate_rad_s.norm(), 1e-10);
  for (double w : s.rotor_speed_rad_s) {
    EXPECT_NEAR(w, hover_rotor_speed_rad_s(p), 1e-8);
  }
  const std::array<double, 4> u = plant.applied_wrench();
  EXPECT_NEAR(u[3], p.mass_kg * p.gravity_m_s2, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(BothFrames, PlantFullHover, ::testing::Values(FrameType::kPlus, FrameType::kX),
                         [](const auto& test_info) { return std::string(frame_name(test_info.param)); });

TEST(PlantFreeFall, BothFidelitiesFallByHalfGTSquared) {
  VehicleParams<double> p = test::os4_params();
  p.drag_x_N_s2_m2 = p.drag_y_N_s2_m2 = p.drag_z_N_s2_m2 = 0.0;
  for (Fidelity fidelity : {Fidelity::kNominal, Fidelity::kFull}) {
    Plant plant(p, fidelity, 1);
    PlantState initial;
    initial.position_m = Eigen::Vector3d(0.0, 0.0, 100.0);
    initial.velocity_m_s = Eigen::Vector3d(1.0, 0.0, 0.0);
    plant.reset(initial);
    for (int k = 0; k < 2000; ++k) {
      plant.step(ActuatorInput{}, 1e-3);
    }
    const double t = 2.0;
    const PlantState& s = plant.state();
    EXPECT_NEAR(s.position_m.z(), 100.0 - 0.5 * p.gravity_m_s2 * t * t, 1e-9);
    EXPECT_NEAR(s.velocity_m_s.z(), -p.gravity_m_s2 * t, 1e-10);
    EXPECT_NEAR(s.position_m.x(), 1.0 * t, 1e-10);
    EXPECT_NEAR(plant.linear_accel_m_s2().z(), -p.gravity_m_s2, 1e-12);
  }
}

// ---------------------------------------------------------------- integration order

// Error of the final state after 0.4 s of a tumbling, torqued body, against a 1/32 step reference.
double rotating_body_error(Fidelity fidelity, double dt) {
  const VehicleParams<double> p = test::asymmetric_params(FrameType::kPlus);
  const auto run = [&](double h) {
    Plant plant(p, fidelity, 1);
    PlantState s = hover_state(p);
    s.euler_rate_rad_s = Eigen::Vector3d(2.0, -1.5, 3.0);
    s.body_rate_rad_s = Eigen::Vector3d(2.0, -1.5, 3.0);
    s.attitude_rad = Eigen::Vector3d(0.1, -0.2, 0.3);
    s.velocity_m_s = Eigen::Vector3d(3.0, -2.0, 1.0);
    plant.reset(s);
    ActuatorInput in = throttle_input(0.62, 0.50, 0.45, 0.58);
    in.wrench = {0.05, -0.03, 0.01, 8.0};
    const int n = static_cast<int>(std::lround(0.4 / h));
    for (int k = 0; k < n; ++k) {
      plant.step(in, h);
    }
    const PlantState& e = plant.state();
    Eigen::Matrix<double, 12, 1> v;
    v << e.attitude_rad, e.body_rate_rad_s, e.position_m, e.velocity_m_s;
    return v;
  };
  return (run(dt) - run(dt / 32.0)).norm();
}

TEST(PlantIntegration, Rk4ErrorFallsSixteenfoldWhenStepIsHalvedInBothFidelities) {
  for (Fidelity fidelity : {Fidelity::kNominal, Fidelity::kFull}) {
    const double e1 = rotating_body_error(fidelity, 4e-3);
    const double e2 = rotating_body_error(fidelity, 2e-3);
    ASSERT_GT(e2, 1e-13) << "error too small to measure an order";
    EXPECT_GT(e1 / e2, 13.0) << "fidelity " << static_cast<int>(fidelity);
    EXPECT_LT(e1 / e2, 19.0) << "fidelity " << static_cast<int>(fidelity);
  }
}

TEST(PlantIntegration, SubstepsDivideTheControlPeriod) {
  // One step of dt with 4 substeps equals four steps of dt/4 with one substep (input held).
  const VehicleParams<double> p = test::asymmetric_params(FrameType::kX);
  Plant a(p, Fidelity::kFull, 4);
  Plant b(p, Fidelity::kFull, 1);
  PlantState s = hover_state(p);
  s.body_rate_rad_s = Eigen::Vector3d(1.0, 0.5, -0.7);
  a.reset(s);
  b.reset(s);
  const ActuatorInput in = throttle_input(0.7, 0.5, 0.6, 0.55);
  a.step(in, 4e-3);
  for (int k = 0; k < 4; ++k) {
    b.step(in, 1e-3);
  }
  EXPECT_LT((a.state().body_rate_rad_s - b.state().body_rate_rad_s).norm(), 1e-14);
  EXPECT_LT(std::abs(a.state().rotor_speed_rad_s[0] - b.state().rotor_speed_rad_s[0]), 1e-10);
  EXPECT_NEAR(a.state().time_s, b.state().time_s, 1e-15);
}

// ---------------------------------------------------------------- rigid body invariants

TEST(PlantRigidBody, TorqueFreeBodyConservesEnergyAndWorldAngularMomentum) {
  const VehicleParams<double> p = test::asymmetric_params(FrameType::kPlus);
  ASSERT_NE(p.inertia_x_kg_m2, p.inertia_y_kg_m2);
  ASSERT_NE(p.inertia_y_kg_m2, p.inertia_z_kg_m2);
  Plant plant(p, Fidelity::kFull, 1);
  PlantState s;  // rotors stopped, throttle zero: no thrust, no rotor momentum
  s.attitude_rad = Eigen::Vector3d(0.1, -0.05, 0.2);
  s.body_rate_rad_s = Eigen::Vector3d(0.3, -0.2, 2.0);
  plant.reset(s);
  const Eigen::Matrix3d j = inertia(p);
  const auto energy = [&](const PlantState& x) { return 0.5 * x.body_rate_rad_s.dot(j * x.body_rate_rad_s); };
  const auto momentum = [&](const PlantState& x) {
    return Eigen::Vector3d(body_to_world(x.attitude_rad) * (j * x.body_rate_rad_s));
  };
  const double e0 = energy(plant.state());
  const Eigen::Vector3d h0 = momentum(plant.state());
  for (int k = 0; k < 3000; ++k) {
    plant.step(ActuatorInput{}, 1e-3);
  }
  // The body really tumbled (p and q exchanged energy), so the check is not trivial.
  EXPECT_GT((plant.state().body_rate_rad_s - s.body_rate_rad_s).norm(), 0.05);
  EXPECT_LT(std::abs(energy(plant.state()) - e0) / e0, 1e-9);
  EXPECT_LT((momentum(plant.state()) - h0).norm() / h0.norm(), 1e-9);
}

TEST(PlantRigidBody, GyroscopicTermTurnsPitchRateIntoPositiveRollAcceleration) {
  // Rotors 1 and 3 spinning (Omega_r > 0): their angular momentum points down (-z). A pitch rate
  // q > 0 turns that vector so that dh/dt = w x h = -q*Jr*Omega_r*e_x; the body must take up
  // +q*Jr*Omega_r about x: roll accelerates positively.
  VehicleParams<double> p = test::os4_params();
  p.thrust_coeff_N_s2 = 0.0;  // no aerodynamic torques, only the gyroscopic coupling
  p.torque_coeff_Nm_s2 = 0.0;
  Plant plant(p, Fidelity::kFull, 1);
  PlantState s;
  s.rotor_speed_rad_s = {300.0, 0.0, 300.0, 0.0};
  s.body_rate_rad_s = Eigen::Vector3d(0.0, 1.0, 0.0);
  plant.reset(s);
  const double hold = p.motor_ke_V_s_rad * 300.0 / p.battery_voltage_V;  // steady throttle with Co = 0
  plant.step(throttle_input(hold, 0.0, hold, 0.0), 1e-4);
  const double expected_dp = 1.0 * p.rotor_inertia_kg_m2 * 600.0 / p.inertia_x_kg_m2;
  EXPECT_GT(plant.state().body_rate_rad_s.x(), 0.0);
  EXPECT_NEAR(plant.state().body_rate_rad_s.x() / 1e-4, expected_dp, 1e-3 * expected_dp);
}

TEST(PlantRigidBody, BodyPlusSpinningDownRotorsConserveTotalAngularMomentum) {
  // No aerodynamics (Ct = Co = 0): the motors brake their rotors, an internal torque. The world-frame
  // total H = R*(J*w + h_r), h_r = -Jr*Omega_r*e_z, must stay constant. This checks the sign of the
  // gyroscopic term and of the rotor reaction torque together.
  VehicleParams<double> p = test::asymmetric_params(FrameType::kX);
  p.thrust_coeff_N_s2 = 0.0;
  p.torque_coeff_Nm_s2 = 0.0;
  Plant plant(p, Fidelity::kFull, 1);
  PlantState s;
  s.rotor_speed_rad_s = {350.0, 100.0, 300.0, 50.0};
  s.body_rate_rad_s = Eigen::Vector3d(0.5, 1.0, 0.2);
  plant.reset(s);
  const Eigen::Matrix3d j = inertia(p);
  const auto total = [&](const PlantState& x) {
    const Eigen::Vector3d h_rotors(0.0, 0.0, -p.rotor_inertia_kg_m2 * gyro_speed_rad_s(x.rotor_speed_rad_s));
    return Eigen::Vector3d(body_to_world(x.attitude_rad) * (j * x.body_rate_rad_s + h_rotors));
  };
  const Eigen::Vector3d h0 = total(plant.state());
  for (int k = 0; k < 5000; ++k) {
    plant.step(ActuatorInput{}, 1e-4);
  }
  EXPECT_LT(gyro_speed_rad_s(plant.state().rotor_speed_rad_s), 20.0);  // most of it was transferred
  EXPECT_LT((total(plant.state()) - h0).norm() / h0.norm(), 1e-9);
}

// ---------------------------------------------------------------- mixing geometry

TEST(PlantMixing, PlusWrenchFromRotorSpeedsIsEq2) {
  const VehicleParams<double> p = test::os4_params();
  Plant plant(p, Fidelity::kFull, 1);
  PlantState s;
  s.rotor_speed_rad_s = {300.0, 250.0, 200.0, 350.0};
  plant.reset(s);
  const double w1 = 300.0 * 300.0;
  const double w2 = 250.0 * 250.0;
  const double w3 = 200.0 * 200.0;
  const double w4 = 350.0 * 350.0;
  const double l = p.arm_length_m;
  const double ct = p.thrust_coeff_N_s2;
  const double co = p.torque_coeff_Nm_s2;
  const std::array<double, 4> u = plant.applied_wrench();
  EXPECT_NEAR(u[0], l * ct * (w1 - w3), 1e-12);
  EXPECT_NEAR(u[1], l * ct * (w2 - w4), 1e-12);
  EXPECT_NEAR(u[2], co * (w1 - w2 + w3 - w4), 1e-14);
  EXPECT_NEAR(u[3], ct * (w1 + w2 + w3 + w4), 1e-12);
  // ... and the body responds to it: at rest, dp = U1/Jx, dq = U2/Jy.
  const Eigen::Vector3d acc = plant.euler_accel_rad_s2();
  EXPECT_NEAR(acc.x(), u[0] / p.inertia_x_kg_m2, 1e-9);
  EXPECT_NEAR(acc.y(), u[1] / p.inertia_y_kg_m2, 1e-9);
}

TEST(PlantMixing, XWrenchFollowsRotorPositions) {
  const VehicleParams<double> p = test::iris_params();
  Plant plant(p, Fidelity::kFull, 1);
  PlantState s;
  s.rotor_speed_rad_s = {800.0, 700.0, 750.0, 900.0};
  plant.reset(s);
  const double a = p.arm_length_m / std::sqrt(2.0);
  const double ct = p.thrust_coeff_N_s2;
  double t[4];
  for (int i = 0; i < 4; ++i) {
    t[i] = ct * s.rotor_speed_rad_s[static_cast<std::size_t>(i)] * s.rotor_speed_rad_s[static_cast<std::size_t>(i)];
  }
  // 1 front-left (+a, +a), 2 back-left (-a, +a), 3 back-right (-a, -a), 4 front-right (+a, -a).
  const double x[4] = {a, -a, -a, a};
  const double y[4] = {a, a, -a, -a};
  double roll = 0.0;
  double pitch = 0.0;
  for (int i = 0; i < 4; ++i) {
    roll += y[i] * t[i];   // (r x F)_x = y F
    pitch -= x[i] * t[i];  // (r x F)_y = -x F
  }
  const std::array<double, 4> u = plant.applied_wrench();
  EXPECT_NEAR(u[0], roll, 1e-12);
  EXPECT_NEAR(u[1], pitch, 1e-12);
  EXPECT_NEAR(u[0], a * ct * (800.0 * 800.0 + 700.0 * 700.0 - 750.0 * 750.0 - 900.0 * 900.0), 1e-12);
  EXPECT_NEAR(u[2], p.torque_coeff_Nm_s2 * (800.0 * 800.0 - 700.0 * 700.0 + 750.0 * 750.0 - 900.0 * 900.0), 1e-14);
  EXPECT_NEAR(u[3], t[0] + t[1] + t[2] + t[3], 1e-12);
}

TEST(PlantMixing, RotorSpeedsForWrenchInvertTheAllocationInBothFrames) {
  for (FrameType frame : {FrameType::kPlus, FrameType::kX}) {
    VehicleParams<double> p = test::iris_params();
    p.frame = frame;
    const Eigen::Matrix4d a = allocation_matrix(p);
    const std::array<double, 4> wrench{0.3, -0.2, 0.05, 16.0};
    const std::array<double, 4> w = rotor_speeds_for_wrench(a.inverse(), wrench);
    const std::array<double, 4> back = wrench_from_rotor_speeds(a, w);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(back[i], wrench[i], 1e-10) << "frame " << static_cast<int>(frame) << " row " << i;
    }
  }
}

// ---------------------------------------------------------------- motors

struct MotorCase {
  const char* name;
  bool iris;
  double speed_fraction_of_hover;
};

void PrintTo(const MotorCase& c, std::ostream* os) { *os << c.name; }

class PlantMotor : public ::testing::TestWithParam<MotorCase> {};

TEST_P(PlantMotor, StepResponseTimeConstantMatchesLinearizedMotorModel) {
  const MotorCase c = GetParam();
  const VehicleParams<double> p = c.iris ? test::iris_params() : test::os4_params();
  const double w0 = c.speed_fraction_of_hover * hover_rotor_speed_rad_s(p);
  const double dw = 0.01 * w0;
  Plant plant(p, Fidelity::kFull, 1);
  PlantState s;
  s.rotor_speed_rad_s.fill(w0);
  plant.reset(s);
  const double throttle = throttle_for_rotor_speed(p, w0 + dw);
  const ActuatorInput in = throttle_input(throttle, throttle, throttle, throttle);
  const double dt = 1e-5;
  const double target = w0 + (1.0 - std::exp(-1.0)) * dw;
  double previous = w0;
  double crossing_s = -1.0;
  for (int k = 1; k < 20000 && crossing_s < 0.0; ++k) {
    plant.step(in, dt);
    const double w = plant.state().rotor_speed_rad_s[0];
    if (w >= target) {
      crossing_s = dt * (k - 1 + (target - previous) / (w - previous));  // interpolate within the step
    }
    previous = w;
  }
  const double r = p.motor_resistance_ohm;
  const double ke = p.motor_ke_V_s_rad;
  const double tau = p.rotor_inertia_kg_m2 * r / (ke * ke + 2.0 * r * p.torque_coeff_Nm_s2 * w0);
  ASSERT_GT(crossing_s, 0.0);
  EXPECT_NEAR(crossing_s, tau, 0.05 * tau) << c.name;
  EXPECT_NEAR(motor_time_constant_s(p, w0), tau, 1e-15);
}

INSTANTIATE_TEST_SUITE_P(OperatingPoints, PlantMotor,
                         ::testing::Values(MotorCase{"os4_hover", false, 1.0}, MotorCase{"os4_low", false, 0.5},
                                           MotorCase{"iris_hover", true, 1.0}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(PlantMotor, IrisTimeConstantAtHoverIsGazeboTimeConstantUp) {
  const VehicleParams<double> p = test::iris_params();
  EXPECT_NEAR(motor_time_constant_s(p, hover_rotor_speed_rad_s(p)), 0.0125, 0.0125 * 0.01);
}

TEST(PlantMotor, SteadyStateHelpersInvertEachOther) {
  const VehicleParams<double> p = test::os4_params();
  for (double w : {0.0, 80.0, 225.0, 370.0}) {
    EXPECT_NEAR(rotor_speed_for_throttle(p, throttle_for_rotor_speed(p, w)), w, 1e-9);
  }
  EXPECT_DOUBLE_EQ(rotor_speed_for_throttle(p, 1.0), p.rotor_speed_max_rad_s);  // clamped like the plant
}

TEST(PlantMotor, RotorSpeedSaturatesAtZeroAndMaximum) {
  VehicleParams<double> p = test::os4_params();
  p.rotor_speed_max_rad_s = 300.0;  // below the free full-throttle speed (393 rad/s)
  Plant plant(p, Fidelity::kFull, 1);
  plant.reset(PlantState{});
  for (int k = 0; k < 500; ++k) {
    plant.step(throttle_input(1.0, 1.7, 1.0, 1.0), 1e-3);  // 1.7 is read as 1
    for (double w : plant.state().rotor_speed_rad_s) {
      ASSERT_LE(w, 300.0);
    }
  }
  for (double w : plant.state().rotor_speed_rad_s) {
    EXPECT_DOUBLE_EQ(w, 300.0);
  }
  // Steps eight times the motor time constant: plain RK4 would overshoot below zero and diverge.
  for (int k = 0; k < 20; ++k) {
    plant.step(throttle_input(0.0, -0.5, 0.0, 0.0), 0.1);
    for (double w : plant.state().rotor_speed_rad_s) {
      ASSERT_GE(w, 0.0);
      ASSERT_LE(w, 300.0);
    }
  }
  for (double w : plant.state().rotor_speed_rad_s) {
    EXPECT_NEAR(w, 0.0, 1e-9);
  }
}

// ---------------------------------------------------------------- nominal model by hand

TEST(PlantNominal, AccelerationsEqualEq5EvaluatedByHand) {
  const VehicleParams<double> p = test::asymmetric_params(FrameType::kPlus);
  GeneralizedForces f;
  f.roll_Nm = 0.11;
  f.pitch_Nm = -0.23;
  f.yaw_Nm = 0.05;
  f.z_N = 0.31;
  f.x_N = -0.42;
  f.y_N = 0.57;
  ConstantDisturbance disturbance(f);
  Plant plant(p, Fidelity::kNominal, 1, &disturbance);
  PlantState s;
  s.attitude_rad = Eigen::Vector3d(0.21, -0.17, 0.73);
  s.euler_rate_rad_s = Eigen::Vector3d(0.55, -0.31, 0.84);
  s.velocity_m_s = Eigen::Vector3d(1.2, -0.7, 0.4);
  plant.reset(s);
  ActuatorInput in;
  in.wrench = {0.05, -0.03, 0.004, 7.0};
  plant.step(in, 1e-4);
  const PlantState& x = plant.state();

  const double jx = p.inertia_x_kg_m2;
  const double jy = p.inertia_y_kg_m2;
  const double jz = p.inertia_z_kg_m2;
  const double m = p.mass_kg;
  const double ct = p.thrust_coeff_N_s2;
  const double co = p.torque_coeff_Nm_s2;
  const double l = p.arm_length_m;
  const auto& u = in.wrench;
  // Mixer inversion of docs/equations.md section 1, then Omega_r and l_g = Jr*Omega_r.
  const double w1 = std::sqrt(u[3] / (4 * ct) + u[0] / (2 * l * ct) + u[2] / (4 * co));
  const double w2 = std::sqrt(u[3] / (4 * ct) + u[1] / (2 * l * ct) - u[2] / (4 * co));
  const double w3 = std::sqrt(u[3] / (4 * ct) - u[0] / (2 * l * ct) + u[2] / (4 * co));
  const double w4 = std::sqrt(u[3] / (4 * ct) - u[1] / (2 * l * ct) - u[2] / (4 * co));
  const double lg = p.rotor_inertia_kg_m2 * (w1 - w2 + w3 - w4);
  const double phi = x.attitude_rad.x();
  const double th = x.attitude_rad.y();
  const double psi = x.attitude_rad.z();
  const double dphi = x.euler_rate_rad_s.x();
  const double dth = x.euler_rate_rad_s.y();
  const double dpsi = x.euler_rate_rad_s.z();
  const double ddphi = ((jy - jz) * dth * dpsi + lg * dth + u[0] + f.roll_Nm) / jx;
  const double ddth = ((jz - jx) * dphi * dpsi - lg * dphi + u[1] + f.pitch_Nm) / jy;
  const double ddpsi = ((jx - jy) * dphi * dth + u[2] + f.yaw_Nm) / jz;
  const Eigen::Vector3d v = x.velocity_m_s;
  const double b4 = std::cos(phi) * std::cos(th);
  const double b5 = std::cos(phi) * std::sin(th) * std::cos(psi) + std::sin(phi) * std::sin(psi);
  const double b6 = std::cos(phi) * std::sin(th) * std::sin(psi) - std::sin(phi) * std::cos(psi);
  const double ddz = (-p.drag_z_N_s2_m2 * std::abs(v.z()) * v.z() - m * p.gravity_m_s2 + b4 * u[3] + f.z_N) / m;
  const double ddx = (-p.drag_x_N_s2_m2 * std::abs(v.x()) * v.x() + b5 * u[3] + f.x_N) / m;
  const double ddy = (-p.drag_y_N_s2_m2 * std::abs(v.y()) * v.y() + b6 * u[3] + f.y_N) / m;

  const Eigen::Vector3d acc = plant.euler_accel_rad_s2();
  EXPECT_NEAR(acc.x(), ddphi, 1e-12 * std::abs(ddphi) + 1e-12);
  EXPECT_NEAR(acc.y(), ddth, 1e-12 * std::abs(ddth) + 1e-12);
  EXPECT_NEAR(acc.z(), ddpsi, 1e-12 * std::abs(ddpsi) + 1e-12);
  const Eigen::Vector3d lin = plant.linear_accel_m_s2();
  EXPECT_NEAR(lin.x(), ddx, 1e-12);
  EXPECT_NEAR(lin.y(), ddy, 1e-12);
  EXPECT_NEAR(lin.z(), ddz, 1e-12);
  EXPECT_NEAR(x.rotor_speed_rad_s[0], w1, 1e-9);
  EXPECT_NEAR(x.rotor_speed_rad_s[3], w4, 1e-9);
  // Body rates are the inverse kinematics of the Euler rates.
  EXPECT_NEAR(x.body_rate_rad_s.x(), dphi - std::sin(th) * dpsi, 1e-14);
  EXPECT_NEAR(x.body_rate_rad_s.y(), std::cos(phi) * dth + std::sin(phi) * std::cos(th) * dpsi, 1e-14);
  EXPECT_NEAR(x.body_rate_rad_s.z(), -std::sin(phi) * dth + std::cos(phi) * std::cos(th) * dpsi, 1e-14);
}

TEST(PlantNominal, ResidualOfNominalModelRecoversInjectedPaperDisturbance) {
  const VehicleParams<double> p = test::os4_params();
  PaperDisturbance paper;
  Plant plant(p, Fidelity::kNominal, 2, &paper);
  PlantState s = hover_state(p);
  s.euler_rate_rad_s = Eigen::Vector3d(0.3, -0.2, 0.1);
  plant.reset(s);
  ActuatorInput in = hover_input(p);
  in.wrench[0] = 0.02;
  for (int k = 0; k < 700; ++k) {
    plant.step(in, 1e-3);
  }
  const PlantState& x = plant.state();
  const double lg = p.rotor_inertia_kg_m2 * gyro_speed_rad_s(x.rotor_speed_rad_s);
  const GeneralizedForces r =
      nominal_model_residual(p, x, plant.euler_accel_rad_s2(), plant.linear_accel_m_s2(), plant.applied_wrench(), lg);
  const GeneralizedForces f = plant.injected_disturbance();
  EXPECT_GT(std::abs(f.roll_Nm), 1.0);  // eq. 35 is large at t = 0.7 s
  EXPECT_NEAR(r.roll_Nm, f.roll_Nm, 1e-9);
  EXPECT_NEAR(r.pitch_Nm, f.pitch_Nm, 1e-9);
  EXPECT_NEAR(r.yaw_Nm, f.yaw_Nm, 1e-9);
  EXPECT_NEAR(r.z_N, f.z_N, 1e-9);
  EXPECT_NEAR(r.x_N, f.x_N, 1e-9);
  EXPECT_NEAR(r.y_N, f.y_N, 1e-9);
}

TEST(PlantFull, AtHoverResidualEqualsInjectedDisturbance) {
  const VehicleParams<double> p = test::iris_params();
  GeneralizedForces f;
  f.roll_Nm = 0.02;
  f.pitch_Nm = -0.01;
  f.yaw_Nm = 0.005;
  f.z_N = 0.3;
  f.x_N = -0.2;
  f.y_N = 0.1;
  ConstantDisturbance disturbance(f);
  Plant plant(p, Fidelity::kFull, 1, &disturbance);
  plant.reset(hover_state(p));
  plant.step(hover_input(p), 1e-6);
  const PlantState& x = plant.state();
  const GeneralizedForces r =
      nominal_model_residual(p, x, plant.euler_accel_rad_s2(), plant.linear_accel_m_s2(), plant.applied_wrench(), 0.0);
  EXPECT_NEAR(r.roll_Nm, f.roll_Nm, 1e-6);
  EXPECT_NEAR(r.pitch_Nm, f.pitch_Nm, 1e-6);
  EXPECT_NEAR(r.yaw_Nm, f.yaw_Nm, 1e-6);
  EXPECT_NEAR(r.z_N, f.z_N, 1e-6);
  EXPECT_NEAR(r.x_N, f.x_N, 1e-6);
  EXPECT_NEAR(r.y_N, f.y_N, 1e-6);
}

TEST(PlantFull, EulerAndLinearAccelerationsMatchFiniteDifferences) {
  const VehicleParams<double> p = test::asymmetric_params(FrameType::kX);
  Plant plant(p, Fidelity::kFull, 1);
  PlantState s = hover_state(p);
  s.attitude_rad = Eigen::Vector3d(0.3, -0.4, 1.0);
  s.body_rate_rad_s = Eigen::Vector3d(1.1, -0.6, 0.9);
  s.velocity_m_s = Eigen::Vector3d(2.0, 1.0, -1.5);
  plant.reset(s);
  const ActuatorInput in = throttle_input(0.7, 0.45, 0.6, 0.5);
  const double dt = 1e-5;
  plant.step(in, dt);
  const Eigen::Vector3d rate1 = plant.state().euler_rate_rad_s;
  const Eigen::Vector3d vel1 = plant.state().velocity_m_s;
  const Eigen::Vector3d acc1 = plant.euler_accel_rad_s2();
  const Eigen::Vector3d lin1 = plant.linear_accel_m_s2();
  plant.step(in, dt);
  const Eigen::Vector3d mid_acc = 0.5 * (acc1 + plant.euler_accel_rad_s2());
  const Eigen::Vector3d mid_lin = 0.5 * (lin1 + plant.linear_accel_m_s2());
  const Eigen::Vector3d fd_acc = (plant.state().euler_rate_rad_s - rate1) / dt;
  const Eigen::Vector3d fd_lin = (plant.state().velocity_m_s - vel1) / dt;
  EXPECT_LT((fd_acc - mid_acc).norm(), 1e-6 * (1.0 + mid_acc.norm()));
  EXPECT_LT((fd_lin - mid_lin).norm(), 1e-6 * (1.0 + mid_lin.norm()));
  EXPECT_GT(mid_acc.norm(), 1.0);  // a non-trivial case
}

// ---------------------------------------------------------------- API contract

TEST(PlantApi, RejectsBadSubstepsAndStep) {
  const VehicleParams<double> p = test::os4_params();
  EXPECT_THROW(Plant(p, Fidelity::kFull, 0), std::invalid_argument);
  VehicleParams<double> no_motor = p;
  no_motor.motor_resistance_ohm = 0.0;
  EXPECT_THROW(Plant(no_motor, Fidelity::kFull, 1), std::invalid_argument);
  EXPECT_NO_THROW(Plant(no_motor, Fidelity::kNominal, 1));
  Plant plant(p, Fidelity::kNominal, 1);
  EXPECT_THROW(plant.step(ActuatorInput{}, 0.0), std::invalid_argument);
  EXPECT_THROW(plant.step(ActuatorInput{}, -1e-3), std::invalid_argument);
}

TEST(PlantApi, NanThrottleReadsAsZero) {
  const VehicleParams<double> p = test::os4_params();
  Plant a(p, Fidelity::kFull, 1);
  Plant b(p, Fidelity::kFull, 1);
  a.reset(hover_state(p));
  b.reset(hover_state(p));
  a.step(throttle_input(std::nan(""), 0.5, 0.5, 0.5), 1e-3);
  b.step(throttle_input(0.0, 0.5, 0.5, 0.5), 1e-3);
  EXPECT_DOUBLE_EQ(a.state().rotor_speed_rad_s[0], b.state().rotor_speed_rad_s[0]);
  EXPECT_TRUE(a.state().body_rate_rad_s.allFinite());
}

}  // namespace
}  // namespace windhover::sil

namespace windhover::control {
// Readable parameter values in test listings.
void PrintTo(FrameType f, std::ostream* os) { *os << (f == FrameType::kPlus ? "plus" : "x"); }
}  // namespace windhover::control
