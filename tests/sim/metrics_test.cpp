// The metrics of summary.json over [settle_s, end] (Metrics, shared by windhover-sim and
// windhover-sil-report): a flight with no step in that window has no metrics, and says so. An RMS
// or a maximum over no samples is not 0, and 0 would read as perfect tracking.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sil/sim/closed_loop.hpp"
#include "sil/sim/sim_options.hpp"
#include "sil/sim/step_record.hpp"
#include "sil/sim/summary_json.hpp"

namespace windhover::sil {
namespace {

StepRecord step_at(double t_s, double x_error_m) {
  StepRecord r;
  r.t_s = t_s;
  r.position_m.x() = x_error_m;  // the reference is 0
  return r;
}

TEST(Metrics, AWindowWithoutSamplesGivesNoNumbers) {
  Metrics metrics(5.0);
  for (int k = 0; k < 300; ++k) {
    metrics.record(step_at(0.01 * k, 0.1));  // 3 s of flight, all before settle_s
  }
  Summary s;
  s.settle_s = 5.0;
  metrics.fill(s);
  EXPECT_EQ(s.metric_samples, 0U);
  EXPECT_DOUBLE_EQ(s.last_step_t_s, 2.99);
  EXPECT_TRUE(std::isnan(s.position_rms_m));
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_TRUE(std::isnan(s.rms_error[i])) << i;
    EXPECT_TRUE(std::isnan(s.max_abs_error[i])) << i;
    EXPECT_TRUE(std::isnan(s.dob_rms_error[i])) << i;
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isnan(s.control_total_variation_per_s[i])) << i;
    EXPECT_TRUE(std::isnan(s.max_abs_u[i])) << i;
  }
  EXPECT_TRUE(std::isnan(s.saturated_fraction));
  EXPECT_TRUE(std::isnan(s.tilt_limited_fraction));
}

TEST(Metrics, SamplesInTheWindowAreMeasured) {
  Metrics metrics(1.0);
  metrics.record(step_at(0.5, 9.0));  // before the window: not counted
  metrics.record(step_at(1.0, 0.3));
  metrics.record(step_at(1.5, 0.4));
  Summary s;
  metrics.fill(s);
  EXPECT_EQ(s.metric_samples, 2U);
  EXPECT_NEAR(s.rms_error[4], std::sqrt((0.09 + 0.16) / 2.0), 1e-12);
  EXPECT_NEAR(s.position_rms_m, s.rms_error[4], 1e-12);
  EXPECT_DOUBLE_EQ(s.max_abs_error[4], 0.4);
  EXPECT_EQ(metrics_absent_reason(s), "");
}

// windhover-sim --scenario hover --duration-s 0.3, in process: the scenario's settling time is 5 s.
TEST(Metrics, AFlightShorterThanTheSettlingTimeReportsNullAndWhy) {
  const RunConfig cfg = make_run_config(
      parse_sim_options({"--out", "d", "--scenario", "hover", "--duration-s", "0.3", "--rate-hz", "400"}));
  const Summary s = run_closed_loop(cfg, nullptr);
  ASSERT_FALSE(s.diverged);
  EXPECT_EQ(s.metric_samples, 0U);
  EXPECT_EQ(s.settle_s, 5.0);  // the scenario's, not cut to the flight's length
  EXPECT_TRUE(std::isnan(s.position_rms_m));

  const nlohmann::json j = summary_to_json(s);
  EXPECT_TRUE(j.at("position_rms_error_m").is_null()) << j.dump();
  EXPECT_TRUE(j.at("rms_error").at("x_m").is_null());
  EXPECT_TRUE(j.at("max_abs_error").at("roll_rad").is_null());
  EXPECT_TRUE(j.at("dob_rms_error").at("z_N").is_null());
  EXPECT_TRUE(j.at("control_total_variation").at("U1").is_null());
  EXPECT_TRUE(j.at("saturated_fraction").is_null());
  EXPECT_TRUE(j.at("max_abs_u").at(0).is_null());
  EXPECT_FALSE(j.at("eta_hat_final").at(0).is_null());  // the final state is not a window metric
  EXPECT_EQ(j.at("metric_samples"), 0);
  const std::string why = j.at("metrics_absent").get<std::string>();
  EXPECT_NE(why.find("no step at or after settle_s = 5 s"), std::string::npos) << why;
  EXPECT_NE(why.find("the flight ended at t = 0.29"), std::string::npos) << why;
  EXPECT_NE(why.find("fly longer than 5 s for metrics"), std::string::npos) << why;

  const std::string table = summary_table(s);
  EXPECT_NE(table.find("no metrics (null in summary.json): no step at or after settle_s = 5 s"), std::string::npos)
      << table;
  EXPECT_EQ(table.find("position RMS"), std::string::npos) << table;
  EXPECT_EQ(table.find("RMS error"), std::string::npos) << table;
}

TEST(Metrics, AFlightLongerThanTheSettlingTimeHasNoAbsentKey) {
  const RunConfig cfg = make_run_config(
      parse_sim_options({"--out", "d", "--scenario", "step", "--duration-s", "0.3", "--rate-hz", "400"}));
  const Summary s = run_closed_loop(cfg, nullptr);  // step: metrics from t = 0
  EXPECT_GT(s.metric_samples, 0U);
  const nlohmann::json j = summary_to_json(s);
  EXPECT_FALSE(j.contains("metrics_absent"));
  EXPECT_TRUE(j.at("position_rms_error_m").is_number());
  EXPECT_NE(summary_table(s).find("position RMS"), std::string::npos);
}

}  // namespace
}  // namespace windhover::sil
