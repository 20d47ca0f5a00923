// The paper's eq. 35, constant and composite disturbances, and how the plant holds them.
#include "sil/plant/disturbance.hpp"
#include "sil/plant/plant.hpp"
#include "tests/plant/test_vehicles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <ostream>

namespace windhover::sil {
namespace {

struct Eq35Case {
  double t_s, phi, dphi, theta, psi;
  double f1, f2, f3, common;  // computed by hand (Python, math module) from docs/equations.md section 6
};

void PrintTo(const Eq35Case& c, std::ostream* os) { *os << "t=" << c.t_s; }

class PaperEq35 : public ::testing::TestWithParam<Eq35Case> {};

TEST_P(PaperEq35, ValuesMatchHandComputedNumbers) {
  const Eq35Case c = GetParam();
  PlantState s;
  s.attitude_rad = Eigen::Vector3d(c.phi, c.theta, c.psi);
  s.euler_rate_rad_s = Eigen::Vector3d(c.dphi, 9.0, -7.0);  // dtheta, dpsi do not enter eq. 35
  s.body_rate_rad_s = Eigen::Vector3d(3.0, 2.0, 1.0);       // nor do body rates
  const GeneralizedForces f = PaperDisturbance::evaluate(c.t_s, s);
  EXPECT_NEAR(f.roll_Nm, c.f1, 1e-12);
  EXPECT_NEAR(f.pitch_Nm, c.f2, 1e-12);
  EXPECT_NEAR(f.yaw_Nm, c.f3, 1e-12);
  EXPECT_NEAR(f.z_N, c.common, 1e-12);
  EXPECT_NEAR(f.x_N, c.common, 1e-12);
  EXPECT_NEAR(f.y_N, c.common, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(HandValues, PaperEq35,
                         ::testing::Values(Eq35Case{0.5, 0.1, 0.7, -0.2, 0.3, 5.82707289707714, 5.746743200591455,
                                                    5.8340410012116015, 5.782172325201155},
                                           Eq35Case{2.3, -0.4, -1.5, 0.6, -2.0, 7.458526654907131, 7.365661072652523,
                                                    7.472812912834073, 7.351644298492993}));

TEST(PaperDisturbance, SampleUsesThePlantStateTime) {
  PaperDisturbance paper;
  PlantState s;
  s.time_s = 0.5;
  s.attitude_rad = Eigen::Vector3d(0.1, -0.2, 0.3);
  s.euler_rate_rad_s = Eigen::Vector3d(0.7, 0.0, 0.0);
  const DisturbanceSample d = paper.sample(s, 1e-3);
  EXPECT_NEAR(d.forces.roll_Nm, 5.82707289707714, 1e-12);
  EXPECT_TRUE(d.wind_m_s.isZero());
}

TEST(CompositeDisturbance, SumsItsParts) {
  GeneralizedForces a;
  a.roll_Nm = 1.0;
  a.z_N = -2.0;
  GeneralizedForces b;
  b.roll_Nm = 0.5;
  b.y_N = 3.0;
  ConstantDisturbance da(a);
  ConstantDisturbance db(b);
  PaperDisturbance paper;
  CompositeDisturbance sum;
  sum.add(da).add(db).add(paper);
  PlantState s;
  s.time_s = 0.5;
  const DisturbanceSample d = sum.sample(s, 1e-3);
  const GeneralizedForces p = PaperDisturbance::evaluate(0.5, s);
  EXPECT_NEAR(d.forces.roll_Nm, 1.5 + p.roll_Nm, 1e-12);
  EXPECT_NEAR(d.forces.z_N, -2.0 + p.z_N, 1e-12);
  EXPECT_NEAR(d.forces.y_N, 3.0 + p.y_N, 1e-12);
  EXPECT_NEAR(d.forces.pitch_Nm, p.pitch_Nm, 1e-12);
}

// Eq. 35's time-only term on F4 alone (the full eq. 35 would also tip the vehicle over).
class VerticalEq35 final : public DisturbanceModel {
 public:
  void reset() override {}
  DisturbanceSample sample(const PlantState& state, double /*dt_s*/) override {
    DisturbanceSample d;
    d.forces.z_N = PaperDisturbance::evaluate(state.time_s, state).z_N;
    return d;
  }
};

TEST(DisturbanceInPlant, SampledAtStepStartAndHeldOverTheStep) {
  control::VehicleParams<double> p = test::os4_params();
  p.drag_z_N_s2_m2 = 0.0;
  VerticalEq35 vertical;
  Plant plant(p, Fidelity::kNominal, 8, &vertical);
  plant.reset(hover_state(p));
  for (int k = 0; k < 250; ++k) {
    plant.step(hover_input(p), 1e-3);
  }
  // The last step started at t = 0.249 s.
  EXPECT_NEAR(plant.injected_disturbance().z_N, PaperDisturbance::evaluate(0.249, PlantState{}).z_N, 1e-12);
  // m*dv = F4 held per step: dv over step k is F4(t_k)*dt/m exactly, not the integral of F4(t).
  double held_vz = 0.0;
  double continuous_vz = 0.0;
  for (int k = 0; k < 250; ++k) {
    held_vz += PaperDisturbance::evaluate(1e-3 * k, PlantState{}).z_N * 1e-3 / p.mass_kg;
    continuous_vz += PaperDisturbance::evaluate(1e-3 * (k + 0.5), PlantState{}).z_N * 1e-3 / p.mass_kg;
  }
  EXPECT_NEAR(plant.state().velocity_m_s.z(), held_vz, 1e-12);
  EXPECT_GT(std::abs(plant.state().velocity_m_s.z() - continuous_vz), 1e-3);  // the hold is visible
}

TEST(DisturbanceInPlant, FullFidelityAddsTorquesInBodyAndForcesInWorld) {
  const control::VehicleParams<double> p = test::os4_params();
  GeneralizedForces f;
  f.roll_Nm = 0.01;
  f.x_N = 0.5;
  ConstantDisturbance c(f);
  Plant plant(p, Fidelity::kFull, 1, &c);
  plant.reset(hover_state(p, Eigen::Vector3d::Zero(), 1.2));  // yawed: body x is not world x
  plant.step(hover_input(p), 1e-6);
  EXPECT_NEAR(plant.linear_accel_m_s2().x(), 0.5 / p.mass_kg, 1e-6);  // world x, whatever the yaw
  EXPECT_NEAR(plant.linear_accel_m_s2().y(), 0.0, 1e-6);
  EXPECT_NEAR(plant.euler_accel_rad_s2().x(), 0.01 / p.inertia_x_kg_m2, 1e-3);  // body roll
}

}  // namespace
}  // namespace windhover::sil
