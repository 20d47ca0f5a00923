#include "firmware/control/sliding_mode_channel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "firmware/control/disturbance_observer.hpp"
#include "scalar_plant.hpp"

namespace windhover::control {
namespace {

struct Reference {
  double pos;
  double vel;
  double acc;
};
using ReferenceFn = std::function<Reference(double)>;
using DisturbanceFn = std::function<double(double)>;

struct LoopRun {
  std::vector<double> time_s;
  std::vector<double> error;
  std::vector<double> surface;
  std::vector<double> lyapunov;  // V of docs/equations.md section 3 for a given eta*
  double control_total_variation_per_s{0.0};
  double final_theta_hat{0.0};
  double final_eta_hat{0.0};
  bool diverged{false};
};

struct LoopSetup {
  ChannelGains gains;
  double mass{1.0};
  double dt_s{1e-3};
  double duration_s{5.0};
  ReferenceFn reference = [](double) { return Reference{1.0, 0.0, 0.0}; };
  DisturbanceFn disturbance = [](double) { return 0.0; };
  bool observer{false};
  float observer_b{5.0F};
  double eta_star{0.0};  // bound on the residual disturbance used in V
};

// Closed loop: channel -> u = w - F_hat -> scalar plant, zero-order hold at dt.
LoopRun simulate(const LoopSetup& setup) {
  SlidingModeChannel channel;
  const auto m = static_cast<float>(setup.mass);
  const auto dt = static_cast<float>(setup.dt_s);
  channel.configure(setup.gains, m, dt);
  DisturbanceObserver dob;
  dob.configure(setup.observer_b, m, dt);
  testing::ScalarPlant plant{setup.mass};
  LoopRun run;
  double previous_u = 0.0;
  double applied = 0.0;
  const auto steps = static_cast<int>(std::lround(setup.duration_s / setup.dt_s));
  for (int k = 0; k < steps; ++k) {
    const double t = k * setup.dt_s;
    const Reference r = setup.reference(t);
    const float f_hat = setup.observer ? dob.update(static_cast<float>(plant.v), static_cast<float>(applied)) : 0.0F;
    const float w = channel.update(static_cast<float>(plant.x - r.pos), static_cast<float>(plant.v - r.vel),
                                   static_cast<float>(r.acc), 0.0F, 0.0F, false);
    const double u = static_cast<double>(w - f_hat);
    const ChannelStatus& st = channel.status();
    const double s = static_cast<double>(st.surface);
    const double theta_err = static_cast<double>(st.theta_hat) - setup.mass;
    const double eta_err = static_cast<double>(st.eta_hat) - setup.eta_star;
    const double rho = static_cast<double>(setup.gains.rho);
    const double gamma = static_cast<double>(setup.gains.gamma);
    run.time_s.push_back(t);
    run.error.push_back(plant.x - r.pos);
    run.surface.push_back(s);
    run.lyapunov.push_back(0.5 * setup.mass * s * s + (rho > 0 ? theta_err * theta_err / (2 * rho) : 0.0) +
                           (gamma > 0 ? eta_err * eta_err / (2 * gamma) : 0.0));
    if (k > 0) {
      run.control_total_variation_per_s += std::fabs(u - previous_u);
    }
    previous_u = u;
    if (!std::isfinite(u) || std::fabs(plant.x) > 1e6) {
      run.diverged = true;
      break;
    }
    plant.step(u, setup.disturbance(t), setup.dt_s);
    applied = u;
  }
  run.control_total_variation_per_s /= setup.duration_s;
  run.final_theta_hat = static_cast<double>(channel.status().theta_hat);
  run.final_eta_hat = static_cast<double>(channel.status().eta_hat);
  return run;
}

double rms_after(const LoopRun& run, double t0_s) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < run.time_s.size(); ++i) {
    if (run.time_s[i] >= t0_s) {
      sum += run.error[i] * run.error[i];
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum / n) : INFINITY;
}

// Gains of a well-damped one-axis position loop on a 1 kg mass.
ChannelGains position_gains() {
  ChannelGains g;
  g.c1 = 3.0F;
  g.c2 = 2.0F;
  g.h = 4.0F;
  g.rho = 0.5F;
  g.gamma = 0.5F;
  g.eta0 = 0.2F;
  g.theta0_ratio = 1.0F;
  g.epsilon = 0.05F;
  g.switching = SwitchingFunction::kSaturation;
  g.adaptation.dead_zone = 0.002F;
  g.adaptation.projection = true;
  return g;
}

TEST(SlidingModeChannel, LyapunovFunctionNonIncreasingWithSignAndBoundedDisturbance) {
  // Roll-like channel of OS4 at 100 kHz, sgn switching, the paper's pure adaptation law,
  // disturbance bounded by eta* = 0.05 N*m < eta_hat(0): V of eq. 12 (without the observer term)
  // may only rise by the sampling residue of the sgn term, O(M*(eta*dt/M)^2) per step.
  LoopSetup setup;
  setup.mass = 7.5e-3;
  setup.dt_s = 1e-5;
  setup.duration_s = 1.0;
  setup.gains.c1 = 15.0F;
  setup.gains.c2 = 15.0F;
  setup.gains.h = 0.5F;
  setup.gains.rho = 1e-3F;
  setup.gains.gamma = 0.5F;
  setup.gains.eta0 = 0.1F;
  setup.gains.theta0_ratio = 1.0F;
  setup.gains.switching = SwitchingFunction::kSign;
  setup.reference = [](double) { return Reference{0.3, 0.0, 0.0}; };
  setup.disturbance = [](double t) { return 0.05 * std::sin(7.0 * t); };
  setup.eta_star = 0.05;
  const LoopRun run = simulate(setup);
  ASSERT_FALSE(run.diverged);
  const double slack = 4.0 * setup.mass * std::pow(0.2 * setup.dt_s / setup.mass, 2);
  double worst_rise = 0.0;
  for (std::size_t i = 1; i < run.lyapunov.size(); ++i) {
    worst_rise = std::max(worst_rise, run.lyapunov[i] - run.lyapunov[i - 1]);
  }
  EXPECT_LE(worst_rise, slack);
  // V falls to the residue of the eta_hat term; S itself reaches the sliding surface.
  EXPECT_LT(run.lyapunov.back(), 0.1 * run.lyapunov.front());
  EXPECT_LT(std::fabs(run.surface.back()), 1e-2);
}

TEST(SlidingModeChannel, LyapunovFunctionRisesWhenDisturbanceExceedsSwitchingGain) {
  // The same loop with a disturbance bound above eta_hat and no adaptation: the proof's condition
  // |F| <= eta* fails and V rises, which shows the check above can fail.
  LoopSetup setup;
  setup.mass = 7.5e-3;
  setup.dt_s = 1e-5;
  setup.duration_s = 1.0;
  setup.gains.c1 = 15.0F;
  setup.gains.c2 = 0.0F;
  setup.gains.h = 0.01F;
  setup.gains.rho = 0.0F;
  setup.gains.gamma = 0.0F;
  setup.gains.eta0 = 0.01F;
  setup.gains.theta0_ratio = 1.0F;
  setup.gains.switching = SwitchingFunction::kSign;
  setup.reference = [](double) { return Reference{0.0, 0.0, 0.0}; };
  setup.disturbance = [](double t) { return 0.5 * std::sin(7.0 * t); };
  const LoopRun run = simulate(setup);
  double worst_rise = 0.0;
  for (std::size_t i = 1; i < run.lyapunov.size(); ++i) {
    worst_rise = std::max(worst_rise, run.lyapunov[i] - run.lyapunov[i - 1]);
  }
  EXPECT_GT(worst_rise, 1e-6);
}

TEST(SlidingModeChannel, TracksAStepWithAConstantDisturbance) {
  LoopSetup setup;
  setup.gains = position_gains();
  setup.duration_s = 12.0;
  setup.disturbance = [](double) { return 0.5; };  // N, unknown to the channel
  const LoopRun run = simulate(setup);
  ASSERT_FALSE(run.diverged);
  EXPECT_LT(std::fabs(run.error.back()), 0.01);  // integral action removes the offset
  EXPECT_LT(rms_after(run, 8.0), 0.01);
}

TEST(SlidingModeChannel, TracksASinusoidWithObserver) {
  LoopSetup setup;
  setup.gains = position_gains();
  setup.duration_s = 20.0;
  setup.reference = [](double t) { return Reference{std::sin(t), std::cos(t), -std::sin(t)}; };
  setup.disturbance = [](double t) { return 0.5 * std::sin(0.5 * t) + 0.3; };
  setup.observer = true;
  const LoopRun with = simulate(setup);
  setup.observer = false;
  const LoopRun without = simulate(setup);
  ASSERT_FALSE(with.diverged);
  EXPECT_LT(rms_after(with, 10.0), 0.01);
  EXPECT_LT(rms_after(with, 10.0), rms_after(without, 10.0));
}

TEST(SlidingModeChannel, FrozenStepHoldsIntegralAndEstimates) {
  // The status reports the values each step used; adaptation and Int(e) act after the step.
  SlidingModeChannel channel;
  channel.configure(position_gains(), 1.0F, 1e-3F);
  channel.update(0.5F, 0.1F, 0.0F, 0.0F, 0.0F, false);  // adapts once, integrates once
  channel.update(0.5F, 0.1F, 0.0F, 0.0F, 0.0F, true);
  const ChannelStatus held = channel.status();
  EXPECT_TRUE(held.frozen);
  EXPECT_FLOAT_EQ(held.integral, 0.5F * 1e-3F);
  EXPECT_GT(held.eta_hat, position_gains().eta0);
  for (int i = 0; i < 100; ++i) {
    channel.update(0.5F, 0.1F, 0.0F, 0.0F, 0.0F, true);
  }
  EXPECT_FLOAT_EQ(channel.status().integral, held.integral);
  EXPECT_FLOAT_EQ(channel.status().eta_hat, held.eta_hat);
  EXPECT_FLOAT_EQ(channel.status().theta_hat, held.theta_hat);
  channel.update(0.5F, 0.1F, 0.0F, 0.0F, 0.0F, false);
  channel.update(0.5F, 0.1F, 0.0F, 0.0F, 0.0F, false);
  EXPECT_GT(channel.status().integral, held.integral);
  EXPECT_GT(channel.status().eta_hat, held.eta_hat);
}

TEST(SlidingModeChannel, DeadZoneStopsAdaptationForSmallSurfaces) {
  SlidingModeChannel channel;
  ChannelGains g = position_gains();
  g.adaptation.dead_zone = 0.1F;
  channel.configure(g, 1.0F, 1e-3F);
  for (int i = 0; i < 1000; ++i) {
    channel.update(0.01F, 0.0F, 0.0F, 0.0F, 0.0F, false);  // S = c1*e = 0.03 < dead zone
  }
  EXPECT_FLOAT_EQ(channel.status().eta_hat, g.eta0);
  EXPECT_FLOAT_EQ(channel.status().theta_hat, 1.0F);
}

TEST(SlidingModeChannel, ProjectionKeepsEstimatesInsideTheirBounds) {
  SlidingModeChannel channel;
  ChannelGains g = position_gains();
  g.rho = 100.0F;
  g.gamma = 100.0F;
  g.adaptation.dead_zone = 0.0F;
  g.adaptation.eta_max = 0.8F;
  channel.configure(g, 1.0F, 1e-3F);
  for (int i = 0; i < 10000; ++i) {
    channel.update(1.0F, 1.0F, 5.0F, 0.0F, 0.0F, false);
  }
  EXPECT_LE(channel.status().theta_hat, g.adaptation.theta_max_ratio * 1.0F);
  EXPECT_GE(channel.status().theta_hat, g.adaptation.theta_min_ratio * 1.0F);
  EXPECT_FLOAT_EQ(channel.status().eta_hat, 0.8F);
}

TEST(SlidingModeChannel, PureLawSwitchingGainDriftsUnderNoiseAndDeadZoneStopsIt) {
  // docs/equations.md section 3: with a boundary layer |S| never reaches 0, so deta = gamma*|S| grows
  // without bound under measurement noise; the dead zone stops the drift.
  auto noisy_hover = [](float dead_zone) {
    SlidingModeChannel channel;
    ChannelGains g = position_gains();
    g.adaptation.projection = false;
    g.adaptation.dead_zone = dead_zone;
    channel.configure(g, 1.0F, 1e-3F);
    unsigned state = 12345U;
    for (int i = 0; i < 60000; ++i) {
      state = state * 1664525U + 1013904223U;  // LCG noise in [-0.01, 0.01] m/s
      const float noise = (static_cast<float>(state >> 8) / 16777216.0F - 0.5F) * 0.02F;
      channel.update(0.0F, noise, 0.0F, 0.0F, 0.0F, false);
    }
    return channel.status().eta_hat;
  };
  const float eta0 = position_gains().eta0;
  EXPECT_GT(noisy_hover(0.0F), eta0 + 0.1F);
  EXPECT_FLOAT_EQ(noisy_hover(0.02F), eta0);
}

// docs/equations.md section 7: inside the boundary layer the fast pole of J*dS = -(h + eta/eps)*S is at
// (h + eta/eps)/J; a zero-order-hold loop needs (h + eta/eps)*dt/J < 2. Below that rate it chatters.
TEST(SlidingModeChannel, BoundaryLayerStabilityLimitIsWhereEquationsPredictIt) {
  LoopSetup setup;
  setup.mass = 7.5e-3;  // OS4 roll
  setup.duration_s = 0.5;
  setup.gains.c1 = 15.0F;
  setup.gains.c2 = 0.0F;  // no integral: e then settles at the rate c1 within the test's 0.5 s
  setup.gains.h = 20.0F;
  setup.gains.eta0 = 5.0F;
  setup.gains.epsilon = 0.01F;
  setup.gains.rho = 0.0F;
  setup.gains.gamma = 0.0F;
  setup.gains.theta0_ratio = 1.0F;
  setup.gains.switching = SwitchingFunction::kSaturation;
  setup.reference = [](double) { return Reference{0.05, 0.0, 0.0}; };
  const double dt_limit = 2.0 * setup.mass / (20.0 + 5.0 / 0.01);  // 28.8 us, i.e. 34.7 kHz
  setup.dt_s = 0.8 * dt_limit;
  const LoopRun stable = simulate(setup);
  setup.dt_s = 1.25 * dt_limit;
  const LoopRun unstable = simulate(setup);
  ASSERT_FALSE(stable.diverged);
  EXPECT_LT(std::fabs(stable.error.back()), 1e-3);
  EXPECT_GT(unstable.control_total_variation_per_s, 100.0 * stable.control_total_variation_per_s);
}

TEST(SlidingModeChannel, ReachingGainStabilityLimitIsWhereEquationsPredictIt) {
  // Without the switching term the pole is h/J: unstable once h*dt/J > 2 (h = 20: 1333 Hz).
  LoopSetup setup;
  setup.mass = 7.5e-3;
  setup.duration_s = 0.5;
  setup.gains.c1 = 15.0F;
  setup.gains.c2 = 0.0F;
  setup.gains.h = 20.0F;
  setup.gains.eta0 = 0.0F;
  setup.gains.rho = 0.0F;
  setup.gains.gamma = 0.0F;
  setup.gains.theta0_ratio = 1.0F;
  setup.reference = [](double) { return Reference{0.05, 0.0, 0.0}; };
  const double dt_limit = 2.0 * setup.mass / 20.0;
  setup.dt_s = 0.8 * dt_limit;
  const LoopRun stable = simulate(setup);
  setup.dt_s = 1.25 * dt_limit;
  const LoopRun unstable = simulate(setup);
  ASSERT_FALSE(stable.diverged);
  EXPECT_LT(std::fabs(stable.error.back()), 1e-3);
  EXPECT_TRUE(unstable.diverged || std::fabs(unstable.error.back()) > 1.0);
}

}  // namespace
}  // namespace windhover::control
