// Wind: 1-cosine gusts, Dryden turbulence statistics and reproducibility, drag on the air-relative
// velocity and the centre-of-pressure torque.
#include "sil/plant/wind.hpp"
#include "sil/plant/plant.hpp"
#include "tests/plant/test_vehicles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace windhover::sil {
namespace {

TEST(DiscreteGust, OneCosinePeaksAtItsLengthAndLastsTwice) {
  DiscreteGust g;
  g.length_m = 20.0;
  g.amplitude_m_s = 4.0;
  EXPECT_DOUBLE_EQ(gust_speed_m_s(g, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(gust_speed_m_s(g, 0.0), 0.0);
  EXPECT_NEAR(gust_speed_m_s(g, 10.0), 2.0, 1e-12);  // half-way up: V_m/2
  EXPECT_NEAR(gust_speed_m_s(g, 20.0), 4.0, 1e-12);  // peak at d_m
  EXPECT_NEAR(gust_speed_m_s(g, 30.0), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(gust_speed_m_s(g, 40.0), 0.0);  // over after 2 d_m
  EXPECT_DOUBLE_EQ(gust_speed_m_s(g, 55.0), 0.0);
  double peak = 0.0;
  for (int i = 0; i <= 4000; ++i) {
    peak = std::max(peak, gust_speed_m_s(g, 0.01 * i));
  }
  EXPECT_NEAR(peak, 4.0, 1e-12);
}

TEST(DiscreteGust, HoldAndRampAndHoldShapes) {
  DiscreteGust g;
  g.length_m = 10.0;
  g.amplitude_m_s = 3.0;
  g.hold_length_m = 5.0;
  EXPECT_DOUBLE_EQ(gust_speed_m_s(g, 12.0), 3.0);
  EXPECT_DOUBLE_EQ(gust_speed_m_s(g, 15.0), 3.0);
  EXPECT_NEAR(gust_speed_m_s(g, 20.0), 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(gust_speed_m_s(g, 25.0), 0.0);
  g.returns_to_zero = false;  // MIL-F-8785C ramp and hold
  EXPECT_DOUBLE_EQ(gust_speed_m_s(g, 1000.0), 3.0);
}

TEST(WindDisturbance, GustInTimeUsesTheAdvectionSpeedAndDirection) {
  WindParams w;
  w.steady_m_s = Eigen::Vector3d(0.0, 2.0, 0.0);  // 2 m/s: the gust field moves past at 2 m/s
  DiscreteGust g;
  g.start_time_s = 1.0;
  g.length_m = 4.0;  // peak 2 s after the start, over at 4 s
  g.amplitude_m_s = 5.0;
  g.direction = Eigen::Vector3d(0.0, 0.0, 2.0);  // vertical, normalized internally
  w.gusts.push_back(g);
  const WindDisturbance wind(w, test::os4_params(), 1);
  EXPECT_DOUBLE_EQ(wind.advection_speed_m_s(), 2.0);
  EXPECT_TRUE(wind.deterministic_wind_m_s(0.5).isApprox(Eigen::Vector3d(0.0, 2.0, 0.0)));
  EXPECT_NEAR(wind.deterministic_wind_m_s(3.0).z(), 5.0, 1e-12);
  EXPECT_NEAR(wind.deterministic_wind_m_s(2.0).z(), 2.5, 1e-12);
  EXPECT_NEAR(wind.deterministic_wind_m_s(5.0).z(), 0.0, 1e-12);
}

TEST(WindDisturbance, RejectsInvalidGusts) {
  WindParams w;
  DiscreteGust g;
  g.length_m = 0.0;
  w.gusts.push_back(g);
  EXPECT_THROW(WindDisturbance(w, test::os4_params(), 1), std::invalid_argument);
  w.gusts[0].length_m = 5.0;
  w.gusts[0].direction = Eigen::Vector3d::Zero();
  EXPECT_THROW(WindDisturbance(w, test::os4_params(), 1), std::invalid_argument);
}

TEST(DrydenScales, LowAltitudeFormulasOfMilF8785C) {
  TurbulenceParams t;
  t.wind_speed_at_20ft_m_s = kW20Moderate_m_s;
  t.altitude_m = 100.0 * kFoot_m;  // h = 100 ft
  const DrydenScales s = dryden_low_altitude(t);
  const double base = 0.177 + 0.000823 * 100.0;  // 0.2593
  EXPECT_NEAR(s.length_w_m, 100.0 * kFoot_m, 1e-12);
  EXPECT_NEAR(s.length_u_m, 100.0 / std::pow(base, 1.2) * kFoot_m, 1e-9);
  EXPECT_NEAR(s.length_u_m, 154.0, 0.2);  // 505 ft
  EXPECT_NEAR(s.sigma_w_m_s, 0.1 * 30.0 * kKnot_m_s, 1e-12);
  EXPECT_NEAR(s.sigma_u_m_s / s.sigma_w_m_s, 1.0 / std::pow(base, 0.4), 1e-12);
  EXPECT_NEAR(s.sigma_u_m_s / s.sigma_w_m_s, 1.716, 1e-3);
  EXPECT_DOUBLE_EQ(s.sigma_v_m_s, s.sigma_u_m_s);
}

std::vector<Eigen::Vector3d> turbulence_run(std::uint64_t seed, int n, double dt, double speed_m_s,
                                            const DrydenScales& scales) {
  DrydenTurbulence turbulence(scales, speed_m_s, seed);
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    out.push_back(turbulence.sample_and_advance(dt));
  }
  return out;
}

DrydenScales light_at_10m() {
  TurbulenceParams t;
  t.wind_speed_at_20ft_m_s = kW20Light_m_s;
  t.altitude_m = 10.0;
  return dryden_low_altitude(t);
}

TEST(DrydenTurbulence, ReproducibleFromTheSeed) {
  const DrydenScales scales = light_at_10m();
  const auto a = turbulence_run(42, 5000, 1e-3, 5.0, scales);
  const auto b = turbulence_run(42, 5000, 1e-3, 5.0, scales);
  const auto c = turbulence_run(43, 5000, 1e-3, 5.0, scales);
  int differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k], b[k]) << "sample " << k;
    differing += a[k] != c[k] ? 1 : 0;
  }
  EXPECT_EQ(differing, 5000);
  // Reset replays the same sequence.
  DrydenTurbulence t(scales, 5.0, 42);
  for (int k = 0; k < 100; ++k) {
    (void)t.sample_and_advance(1e-3);
  }
  t.reset();
  EXPECT_EQ(t.sample_and_advance(1e-3), a[0]);
}

TEST(DrydenTurbulence, StandardDeviationsAndCorrelationMatchTheModel) {
  // Light turbulence at 10 m (sigma_w = 0.77 m/s, sigma_u = 1.46 m/s, L_u = 67 m, L_w = 10 m) at 20 m/s;
  // 4,000 s of samples: about 1,200 correlation times of u.
  const DrydenScales scales = light_at_10m();
  const double speed = 20.0;
  const double dt = 0.01;
  const int n = 400000;
  const auto s = turbulence_run(7, n, dt, speed, scales);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : s) {
    mean += v;
  }
  mean /= n;
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const auto& v : s) {
    var += (v - mean).cwiseAbs2();
  }
  var /= n - 1;
  EXPECT_NEAR(std::sqrt(var.x()), scales.sigma_u_m_s, 0.1 * scales.sigma_u_m_s);
  EXPECT_NEAR(std::sqrt(var.y()), scales.sigma_v_m_s, 0.1 * scales.sigma_v_m_s);
  // w decorrelates in L_w/V = 0.5 s, so 4,000 s pin its deviation down to about 0.7 % (1 sigma over
  // seeds); u and v (3.4 s) to about 2.5 %. Hence 3 % for w, the specified ~10 % for u and v.
  EXPECT_NEAR(std::sqrt(var.z()), scales.sigma_w_m_s, 0.03 * scales.sigma_w_m_s);
  // Autocorrelation at lag T = L/V: exp(-1) for u (first order); (1 - 1/2) exp(-1) for w (Dryden lateral).
  const auto correlation = [&](int axis, int lag) {
    double c = 0.0;
    for (int k = 0; k + lag < n; ++k) {
      c += (s[static_cast<std::size_t>(k)](axis) - mean(axis)) *
           (s[static_cast<std::size_t>(k + lag)](axis) - mean(axis));
    }
    return c / (n - lag) / var(axis);
  };
  const int lag_u = static_cast<int>(std::lround(scales.length_u_m / speed / dt));
  const int lag_w = static_cast<int>(std::lround(scales.length_w_m / speed / dt));
  EXPECT_NEAR(correlation(0, lag_u), std::exp(-1.0), 0.08);
  EXPECT_NEAR(correlation(2, lag_w), 0.5 * std::exp(-1.0), 0.05);
}

TEST(WindDisturbance, SteadyWindEqualToGroundSpeedLeavesNoDrag) {
  const control::VehicleParams<double> p = test::os4_params();
  WindParams w;
  w.steady_m_s = Eigen::Vector3d(3.0, -1.0, 0.5);
  WindDisturbance wind(w, p, 3);
  for (Fidelity fidelity : {Fidelity::kNominal, Fidelity::kFull}) {
    Plant plant(p, fidelity, 1, &wind);
    PlantState s = hover_state(p);
    s.velocity_m_s = w.steady_m_s;  // drifting with the air mass
    plant.reset(s);
    plant.step(hover_input(p), 1e-4);
    EXPECT_LT(plant.linear_accel_m_s2().norm(), 1e-6);
    // At rest in that wind the drag pushes downwind: -k |v - w| (v - w) with v = 0.
    s.velocity_m_s.setZero();
    plant.reset(s);
    plant.step(hover_input(p), 1e-6);
    EXPECT_NEAR(plant.linear_accel_m_s2().x(), p.drag_x_N_s2_m2 * 9.0 / p.mass_kg, 1e-4);
    EXPECT_NEAR(plant.linear_accel_m_s2().y(), -p.drag_y_N_s2_m2 * 1.0 / p.mass_kg, 1e-4);
    EXPECT_TRUE(plant.wind_m_s().isApprox(w.steady_m_s));
  }
}

TEST(WindDisturbance, CentreOfPressureAboveCentreOfMassTipsTheTopDownwind) {
  // Wind from behind (+x) on a vehicle at rest: drag force +x at a point 5 cm above the CoM gives
  // torque r x F = (0, 0, 0.05) x (F, 0, 0) = (0, 0.05 F, 0): positive pitch (nose down in this frame).
  const control::VehicleParams<double> p = test::os4_params();
  WindParams w;
  w.steady_m_s = Eigen::Vector3d(4.0, 0.0, 0.0);
  w.center_of_pressure_body_m = Eigen::Vector3d(0.0, 0.0, 0.05);
  WindDisturbance wind(w, p, 3);
  const DisturbanceSample d = wind.sample(hover_state(p), 1e-3);
  const double force = p.drag_x_N_s2_m2 * 16.0;
  EXPECT_NEAR(d.forces.pitch_Nm, 0.05 * force, 1e-12);
  EXPECT_NEAR(d.forces.roll_Nm, 0.0, 1e-12);
  EXPECT_NEAR(d.forces.yaw_Nm, 0.0, 1e-12);
}

TEST(WindDisturbance, PlantResetRepeatsATurbulentRunExactly) {
  const control::VehicleParams<double> p = test::iris_params();
  WindParams w;
  w.steady_m_s = Eigen::Vector3d(5.0, 0.0, 0.0);
  w.turbulence.wind_speed_at_20ft_m_s = kW20Moderate_m_s;
  WindDisturbance wind(w, p, 99);
  ASSERT_TRUE(wind.has_turbulence());
  Plant plant(p, Fidelity::kFull, 2, &wind);
  const auto run = [&] {
    plant.reset(hover_state(p));
    for (int k = 0; k < 2000; ++k) {
      plant.step(hover_input(p), 1e-3);
    }
    return plant.state();
  };
  const PlantState first = run();
  const PlantState second = run();
  EXPECT_EQ(first.position_m, second.position_m);
  EXPECT_EQ(first.attitude_rad, second.attitude_rad);
  EXPECT_GT(first.position_m.norm(), 0.01);  // the wind did push it
}

}  // namespace
}  // namespace windhover::sil
