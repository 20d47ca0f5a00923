// Closed-loop behaviour of the whole cascade on the simulated plant: the bounds the README
// documents, and the discrete-time limits of equations.md section 7 found where they are predicted.
#include <gtest/gtest.h>

#include <cmath>

#include "run_helpers.hpp"

namespace windhover::sil {
namespace {

using testing::make_config;

// ---- the paper scenario: eq. 35, nominal plant, the paper's gains (sil/config/gains/paper.json)

// The README's criterion for "works": not diverged, position RMS <= 1 cm, attitude RMS <= 0.01 rad,
// and the attitude observers reproduce eq. 35 (figures 2-4) to an RMS error of 0.5 N m, 5% of its
// 10 N m amplitude.
constexpr double kPaperPositionRms_m = 0.01;
constexpr double kPaperAttitudeRms_rad = 0.01;
constexpr double kPaperDobRms_Nm = 0.5;

TEST(PaperScenario, MeetsTheDocumentedBoundsAtItsControlRate) {
  const RunConfig cfg = make_config("paper", "iris", find_scenario("paper").default_rate_hz);
  ASSERT_EQ(cfg.rate_hz, 5000.0);
  const Summary s = run_closed_loop(cfg, nullptr);
  ASSERT_FALSE(s.diverged) << s.diverged_reason;
  EXPECT_LT(s.position_rms_m, kPaperPositionRms_m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(s.rms_error[static_cast<std::size_t>(i)], kPaperAttitudeRms_rad) << "axis " << i;
    EXPECT_LT(s.dob_rms_error[static_cast<std::size_t>(i)], kPaperDobRms_Nm) << "axis " << i;
  }
}

TEST(PaperScenario, ObserversMissTheDisturbanceAtTwoKilohertz) {
  const Summary s = run_closed_loop(make_config("paper", "iris", 2000.0), nullptr);
  EXPECT_GT(std::max(s.dob_rms_error[0], s.dob_rms_error[1]), kPaperDobRms_Nm);
}

// equations.md section 7: inside the boundary layer the yaw channel's pole is (h + eta/eps)/Jz,
// which a zero-order-hold loop follows only while it times dt stays below 2: with the paper's
// h = 20, eta = 5, eps = 0.01 and the Iris' Jz = 0.055225 that needs 4.7 kHz. Below it the yaw
// torque chatters at the sample rate; above it it does not.
TEST(PaperScenario, YawChattersBelowThePredictedRateAndNotAboveIt) {
  const double jz = 0.055225;
  const double predicted_hz = (20.0 + 5.0 / 0.01) / (2.0 * jz);
  RunConfig cfg = make_config("paper", "iris", 0.8 * predicted_hz);
  cfg.duration_s = 8.0;
  const Summary below = run_closed_loop(cfg, nullptr);
  cfg.rate_hz = 1.25 * predicted_hz;
  const Summary above = run_closed_loop(cfg, nullptr);
  ASSERT_FALSE(above.diverged);
  EXPECT_GT(below.control_total_variation_per_s[2], 100.0 * above.control_total_variation_per_s[2]);
  // The pure law drifts while the channel chatters; above the limit eta_hat stays near its 5.0.
  EXPECT_GT(below.eta_hat_final[2], 6.0);
  EXPECT_LT(above.eta_hat_final[2], 5.1);
}

TEST(PaperScenario, PureInertiaLawFromZeroDivergesEvenAtTwentyKilohertz) {
  // equations.md section 7: dtheta_hat = -rho*q*S with rho = 20 and theta_hat(0) = 0, unbounded.
  RunConfig cfg = make_config("paper", "iris", 20000.0);
  cfg.duration_s = 2.0;
  for (auto& g : cfg.gains.channel) {
    g.adaptation.projection = false;
  }
  const Summary s = run_closed_loop(cfg, nullptr);
  EXPECT_TRUE(s.diverged);
  EXPECT_LT(s.diverged_at_s, 1.0);
}

TEST(PaperScenario, TiltLimitDecidesWhetherXAndYCanTrack) {
  // Cancelling eq. 35's 10 N on x, y and z at once needs 72 deg of tilt on the Iris.
  RunConfig cfg = make_config("paper", "iris", 5000.0);
  cfg.duration_s = 10.0;
  const Summary wide = run_closed_loop(cfg, nullptr);
  cfg.gains.tilt_max_rad = 0.6F;
  const Summary narrow = run_closed_loop(cfg, nullptr);
  ASSERT_FALSE(wide.diverged);
  EXPECT_GT(narrow.tilt_limited_fraction, 0.1);
  EXPECT_GT(narrow.diverged ? 1e9 : narrow.position_rms_m, 20.0 * wide.position_rms_m);
}

// ---- the tuned gain sets: full fidelity, wind gusts and turbulence, 20% mass and inertia mismatch

struct FlightCase {
  const char* scenario;
  const char* airframe;
  double rate_hz;
  double max_position_rms_m;
};

class TunedFlight : public ::testing::TestWithParam<FlightCase> {};

TEST_P(TunedFlight, StaysWithinItsPositionBound) {
  const FlightCase c = GetParam();
  const RunConfig cfg = make_config(c.scenario, c.airframe, c.rate_hz);
  ASSERT_EQ(cfg.scenario.fidelity, Fidelity::kFull);
  ASSERT_EQ(cfg.scenario.disturbance, DisturbanceKind::kWind);
  ASSERT_DOUBLE_EQ(cfg.scenario.mismatch, 0.2);
  const Summary s = run_closed_loop(cfg, nullptr);
  ASSERT_FALSE(s.diverged) << s.diverged_reason;
  EXPECT_LT(s.position_rms_m, c.max_position_rms_m);
  EXPECT_LT(s.rms_error[2], 0.05);  // yaw held
  EXPECT_LT(s.saturated_fraction, 0.01);
}

// figure8's target is the 0.15 m; hover must hold within 0.1 m.
INSTANTIATE_TEST_SUITE_P(BothAirframesBothRates, TunedFlight,
                         ::testing::Values(FlightCase{"hover", "iris", 1000.0, 0.10},
                                           FlightCase{"hover", "iris", 400.0, 0.10},
                                           FlightCase{"hover", "os4", 1000.0, 0.10},
                                           FlightCase{"hover", "os4", 400.0, 0.10},
                                           FlightCase{"figure8", "iris", 1000.0, 0.15},
                                           FlightCase{"figure8", "iris", 400.0, 0.15},
                                           FlightCase{"figure8", "os4", 1000.0, 0.15},
                                           FlightCase{"figure8", "os4", 400.0, 0.15}),
                         [](const ::testing::TestParamInfo<FlightCase>& p) {
                           return std::string(p.param.scenario) + "_" + p.param.airframe + "_" +
                                  std::to_string(static_cast<int>(p.param.rate_hz)) + "Hz";
                         });

TEST(TunedFlight, StepsSettleOnEveryAxis) {
  const Summary s = run_closed_loop(make_config("step", "iris", 1000.0), nullptr);
  ASSERT_FALSE(s.diverged);
  // 1 m steps at 2, 6 and 10 s, 0.5 rad of yaw at 14 s: bounded overshoot.
  EXPECT_LT(s.max_abs_error[3], 1.1);
  EXPECT_LT(s.max_abs_error[4], 1.1);
  EXPECT_LT(s.max_abs_error[2], 0.55);
}

TEST(TunedFlight, SameSeedRepeatsExactlyAndAnotherSeedDiffers) {
  RunConfig cfg = make_config("hover", "iris", 1000.0);
  cfg.duration_s = 10.0;  // metrics start at the scenario's settle_s = 5 s
  cfg.noise = SensorNoise{0.002, 0.01, 0.01, 0.02, 5.0};
  const Summary a = run_closed_loop(cfg, nullptr);
  const Summary b = run_closed_loop(cfg, nullptr);
  cfg.seed = 2;
  const Summary c = run_closed_loop(cfg, nullptr);
  EXPECT_EQ(a.rms_error, b.rms_error);
  EXPECT_EQ(a.control_total_variation_per_s, b.control_total_variation_per_s);
  EXPECT_NE(a.rms_error, c.rms_error);
}

// equations.md section 7: with the same c = 15 and h = 20 on the position loops as on the attitude
// loops there is no time-scale separation; the horizontal loop then fails to track.
TEST(TunedFlight, PaperPositionGainsOnTheTunedAttitudeLoopsLoseTheFigureEight) {
  RunConfig cfg = make_config("figure8", "iris", 1000.0);
  const Summary tuned = run_closed_loop(cfg, nullptr);
  for (const auto axis : {control::kX, control::kY}) {
    auto& g = cfg.gains.channel[axis];
    g.c1 = 15.0F;
    g.c2 = 15.0F;
    g.h = 20.0F;
  }
  const Summary paper_outer = run_closed_loop(cfg, nullptr);
  ASSERT_FALSE(tuned.diverged);
  EXPECT_GT(paper_outer.diverged ? 1e9 : paper_outer.position_rms_m, 3.0 * tuned.position_rms_m);
}

}  // namespace
}  // namespace windhover::sil
