// Every controller of the comparison flies the comparison's hover (full fidelity at 1 kHz, gusts
// and light turbulence, 20 % heavier than nominal; run 0 of campaign seed 1) on both airframes.
//
// Documented bounds (docs/comparison.md), on the 3-D position error RMS after 5 s:
//   asmc-dob                 0.05 m   (measured 0.025 m Iris, 0.010 m OS4)
//   asmc, smc-bl, pid        0.20 m   (measured 0.09-0.12 m Iris, 0.04-0.05 m OS4)
// and for each of them: no divergence, mixer saturated in under 1 % of the steps.
//   smc (fixed eta above the disturbance bound, the tuned sets' boundary layer): does not fly.
// Its switching gain over the boundary layer makes a loop gain far above the rotors' bandwidth; it
// chatters (torque total variation > 30 x asmc-dob's) or falls.
#include <gtest/gtest.h>

#include <algorithm>
#include <ostream>

#include "sil/compare/campaign.hpp"
#include "sil/compare/executor.hpp"

namespace windhover::sil {
namespace {

const std::vector<RunResult>& hover_flights() {
  static const std::vector<RunResult> results = [] {
    CampaignSpec spec;
    spec.seed = 1;
    spec.runs = 1;
    spec.scenarios = {"hover"};
    spec.rates = {"1000"};
    const Resources resources = load_resources(spec);
    return run_jobs(
        enumerate_jobs(spec), [&](const Job& j) { return run_job(j, resources, spec); }, default_thread_count(),
        ProgressMode::kOff);
  }();
  return results;
}

const RunResult& flight(const std::string& airframe, const std::string& controller) {
  const auto& all = hover_flights();
  const auto it = std::find_if(
      all.begin(), all.end(), [&](const RunResult& r) { return r.airframe == airframe && r.controller == controller; });
  EXPECT_NE(it, all.end());
  return *it;
}

double torque_tv(const RunResult& r) { return r.control_tv_per_s[0] + r.control_tv_per_s[1] + r.control_tv_per_s[2]; }

struct HoverCase {
  const char* airframe;
  const char* controller;
  double position_rms_bound_m;

  friend void PrintTo(const HoverCase& c, std::ostream* os) {
    *os << c.controller << " on " << c.airframe << ", position RMS < " << c.position_rms_bound_m << " m";
  }
};

class HoverFlight : public ::testing::TestWithParam<HoverCase> {};

TEST_P(HoverFlight, StaysWithinItsDocumentedBound) {
  const HoverCase& c = GetParam();
  const RunResult& r = flight(c.airframe, c.controller);
  ASSERT_FALSE(r.diverged) << "diverged at " << r.diverged_at_s << " s";
  EXPECT_EQ(r.steps, 30000U);
  EXPECT_LT(r.position_rms_m, c.position_rms_bound_m);
  EXPECT_LT(r.saturated_fraction, 0.01);
  EXPECT_LT(r.rms_error[2], 0.01);  // yaw held
  EXPECT_GT(r.energy_aero_J, 0.0);
}

INSTANTIATE_TEST_SUITE_P(EveryFlyingController, HoverFlight,
                         ::testing::Values(HoverCase{"iris", "asmc-dob", 0.05}, HoverCase{"iris", "asmc", 0.2},
                                           HoverCase{"iris", "smc-bl", 0.2}, HoverCase{"iris", "pid", 0.2},
                                           HoverCase{"os4", "asmc-dob", 0.05}, HoverCase{"os4", "asmc", 0.2},
                                           HoverCase{"os4", "smc-bl", 0.2}, HoverCase{"os4", "pid", 0.2}),
                         [](const ::testing::TestParamInfo<HoverCase>& p) {
                           std::string name = std::string(p.param.airframe) + "_" + p.param.controller;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(HoverFlight, ClassicSmcWithTheTunedBoundaryLayerChattersOrFalls) {
  for (const char* airframe : {"iris", "os4"}) {
    const RunResult& smc = flight(airframe, "smc");
    const RunResult& asmc_dob = flight(airframe, "asmc-dob");
    EXPECT_TRUE(smc.diverged || torque_tv(smc) > 30.0 * torque_tv(asmc_dob))
        << airframe << ": smc torque TV " << torque_tv(smc) << ", asmc-dob " << torque_tv(asmc_dob);
  }
}

// The paper's claim in its own terms: compensating the disturbance leaves less for the adaptive
// switching gains to cover, so they end lower with the observer than without it.
TEST(HoverFlight, ObserverKeepsTheAdaptedSwitchingGainsLower) {
  for (const char* airframe : {"iris", "os4"}) {
    const RunResult& with = flight(airframe, "asmc-dob");
    const RunResult& without = flight(airframe, "asmc");
    double sum_with = 0.0;
    double sum_without = 0.0;
    for (const std::size_t axis : {3U, 4U, 5U}) {  // z, x, y: where the wind acts
      // Equal where neither left its dead zone (both still at eta0).
      EXPECT_LE(with.eta_hat_final[axis], without.eta_hat_final[axis]) << airframe << " axis " << axis;
      sum_with += with.eta_hat_final[axis];
      sum_without += without.eta_hat_final[axis];
    }
    EXPECT_LT(sum_with, 0.9 * sum_without) << airframe;
    EXPECT_LT(with.position_rms_m, 0.5 * without.position_rms_m) << airframe;
  }
}

}  // namespace
}  // namespace windhover::sil
