// Closed-loop behaviour of the whole cascade on the simulated plant: the bounds docs/paper.md and docs/flying.md
// documents, and the discrete-time limits of docs/equations.md section 7 found where they are predicted.
// Bounds are physical (docs/paper.md's criterion, the requirements, the predicted limits) or, where a
// comment says so, 1.5x a measured value; drifts inside them are what baselines.check catches
// (tests/baselines, the same flights within 20%).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "run_helpers.hpp"
#include "sil/missions/mission.hpp"
#include "sil/plant/plant.hpp"

namespace windhover::sil {
namespace {

using testing::make_config;

// ---- the paper scenario: eq. 35, nominal plant, the paper's gains (sil/config/gains/paper.json)

// docs/paper.md's criterion for "works": not diverged, position RMS <= 1 cm, attitude RMS <= 0.01 rad,
// and the attitude observers reproduce eq. 35 (figures 2-4) to an RMS error of 0.5 N m, 5% of its
// 10 N m amplitude. A physical bound, kept as it is although the 5 kHz flight is well inside it
// (1.75 mm, 0.0026 rad, 0.35 N m): a regression inside it is what baselines.check catches
// (tests/baselines/sim.json "paper/..." and rate_sweep.json, every figure within 20%).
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

// docs/equations.md section 7: inside the boundary layer the yaw channel's pole is (h + eta/eps)/Jz,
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
  // docs/equations.md section 7: dtheta_hat = -rho*q*S with rho = 20 and theta_hat(0) = 0, unbounded.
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
  double max_position_rms_m;         // the requirement: hover within 0.1 m, figure8 the 0.15 m
  double regression_position_rms_m;  // 1.5x the measured RMS (INSTANTIATE below): catches a regression
};                                   // in builds that do not run baselines.check (aarch64, sanitizers)

// Yaw is held: 2e-4 rad is 1.5x the largest measured yaw RMS (1.32e-4 rad, figure8 on the Iris at
// 1 kHz; the others 1.4e-6 to 1.23e-4), where the requirement "held" would allow 0.05 rad.
constexpr double kTunedYawRms_rad = 2e-4;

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
  EXPECT_LT(s.position_rms_m, c.regression_position_rms_m);
  EXPECT_LT(s.rms_error[2], kTunedYawRms_rad);
  EXPECT_LT(s.saturated_fraction, 0.01);  // the rotors do not saturate in these flights (measured 0)
}

// The regression bounds are 1.5x the position RMS measured with
// windhover-sim --scenario S --airframe A --rate-hz R --out DIR (summary.json position_rms_error_m):
// hover iris 0.0393 m (1 kHz), 0.0289 (400 Hz); hover os4 0.0165, 0.0120; figure8 iris 0.0412, 0.0358;
// figure8 os4 0.0331, 0.0329. baselines.check holds the same flights to 20%.
INSTANTIATE_TEST_SUITE_P(BothAirframesBothRates, TunedFlight,
                         ::testing::Values(FlightCase{"hover", "iris", 1000.0, 0.10, 0.059},
                                           FlightCase{"hover", "iris", 400.0, 0.10, 0.044},
                                           FlightCase{"hover", "os4", 1000.0, 0.10, 0.025},
                                           FlightCase{"hover", "os4", 400.0, 0.10, 0.018},
                                           FlightCase{"figure8", "iris", 1000.0, 0.15, 0.062},
                                           FlightCase{"figure8", "iris", 400.0, 0.15, 0.054},
                                           FlightCase{"figure8", "os4", 1000.0, 0.15, 0.050},
                                           FlightCase{"figure8", "os4", 400.0, 0.15, 0.050}),
                         [](const ::testing::TestParamInfo<FlightCase>& p) {
                           return std::string(p.param.scenario) + "_" + p.param.airframe + "_" +
                                  std::to_string(static_cast<int>(p.param.rate_hz)) + "Hz";
                         });

// Steps of 1 m in x (at 2 s), y (6 s), z (10 s) and 0.5 rad in yaw (14 s; sil/missions/mission.hpp).
// What settling the design promises: on the sliding surface S = c2*Int(e) + de + c1*e = 0 the error
// obeys e'' + c1*e' + c2*e = 0 (S differentiated), with roots (c1 -+ sqrt(c1^2 - 4*c2))/2: on the
// Iris 0.24 and 1.26 rad/s for x and y (c1 1.5, c2 0.3), 0.29 and 1.71 for z, 0.27 and 3.73 for
// yaw. The integral gathered during the step's transient leaves an overshoot in the slow mode,
// which then decays at the slow root. So, per axis, in a window from 1 s (the reaching phase) plus
// 4/fast root (the fast mode down to 2%) after its step to the end of the flight, across the
// later steps of the other axes:
//   * the error stays within 15% of the step (measured 11.9% x, 11.9% y, 12.2% z, 5.4% yaw), and
//   * from its largest value in the window to the end of the flight it decays at least at 0.8 x the
//     slow root, the 20% for what the linear surface model leaves out (boundary layer, drag, the
//     fast mode's rest; measured 0.97-0.99 x the root on every axis): slower settling, or an error
//     that stops decaying, fails. (The rate is taken over the whole window: just after the window
//     opens the decay is still slower than the root, 0.8 x it over the first second on x and y.)
// Measured with windhover-sim --scenario step --airframe iris --rate-hz 1000 --out DIR (the e_x_m,
// e_y_m, e_z_m and e_yaw_rad columns of DIR/log.csv).
TEST(TunedFlight, StepsSettleOnEveryAxis) {
  struct Step {
    const char* name;
    control::Axis axis;
    double at_s;
    double height;
  };
  const std::array<Step, 4> steps{{{"x", control::kX, 2.0, 1.0},
                                   {"y", control::kY, 6.0, 1.0},
                                   {"z", control::kZ, 10.0, 1.0},
                                   {"yaw", control::kYaw, 14.0, 0.5}}};
  RunConfig cfg = make_config("step", "iris", 1000.0);
  const missions::Mission mission = cfg.scenario.mission;
  const auto reference = [mission](control::Axis axis, double t) {
    const control::Setpoint sp = missions::mission_setpoint(mission, static_cast<float>(t));
    const control::AxisReference& r = axis == control::kX   ? sp.x
                                      : axis == control::kY ? sp.y
                                      : axis == control::kZ ? sp.z
                                                            : sp.yaw;
    return static_cast<double>(r.pos);
  };
  std::vector<double> t_s;
  std::array<std::vector<double>, 6> error;  // by control::Axis; roll and pitch unused
  cfg.on_step = [&](const StepSample& sample) {
    const PlantState& state = sample.plant.state();
    t_s.push_back(sample.t_s);
    error[control::kX].push_back(state.position_m.x() - reference(control::kX, sample.t_s));
    error[control::kY].push_back(state.position_m.y() - reference(control::kY, sample.t_s));
    error[control::kZ].push_back(state.position_m.z() - reference(control::kZ, sample.t_s));
    error[control::kYaw].push_back(state.attitude_rad.z() - reference(control::kYaw, sample.t_s));
  };
  const Summary s = run_closed_loop(cfg, nullptr);
  ASSERT_FALSE(s.diverged) << s.diverged_reason;
  const double end_s = t_s.back();
  for (const Step& step : steps) {
    // The table above is the mission's: its reference steps by `height` at `at_s`.
    ASSERT_NEAR(reference(step.axis, step.at_s) - reference(step.axis, step.at_s - 0.01), step.height, 1e-6)
        << step.name;
    const control::ChannelGains& g = cfg.gains.channel[step.axis];
    const double c1 = static_cast<double>(g.c1);
    const double root = std::sqrt(c1 * c1 - 4.0 * static_cast<double>(g.c2));
    const double slow = 0.5 * (c1 - root);
    const double fast = 0.5 * (c1 + root);
    const double window_s = step.at_s + 1.0 + 4.0 / fast;
    ASSERT_LT(window_s + 2.0, end_s) << step.name << ": the flight ends before its window";
    const std::vector<double>& e = error[step.axis];
    std::size_t peak = 0;
    for (std::size_t k = 0; k < e.size(); ++k) {
      if (t_s[k] >= window_s && (peak == 0 || std::fabs(e[k]) > std::fabs(e[peak]))) {
        peak = k;
      }
    }
    EXPECT_LT(std::fabs(e[peak]), 0.15 * step.height) << step.name << " at " << t_s[peak] << " s";
    const double settled = std::fabs(e[peak]) * std::exp(-0.8 * slow * (end_s - t_s[peak]));
    EXPECT_LT(std::fabs(e.back()), settled) << step.name << " does not settle at 0.8 x the design's " << slow
                                            << " rad/s from " << std::fabs(e[peak]) << " at " << t_s[peak] << " s";
  }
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

// docs/equations.md section 7: with the same c = 15 and h = 20 on the position loops as on the attitude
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
