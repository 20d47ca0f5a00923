// results.csv round trip and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sil/compare/results_csv.hpp"

namespace windhover::sil {
namespace {

RunResult example() {
  RunResult r;
  r.job = 12345678901ULL;
  r.scenario = "hover-storm";
  r.airframe = "os4";
  r.rate_hz = 400.0;
  r.controller = "smc-bl";
  r.run = 17;
  r.seed = 0xFEDCBA9876543210ULL;
  r.mass_factor = 1.0 / 3.0;
  r.motor_time_constant_factor = 1.9999999999999998;
  r.delay_steps = 2;
  r.diverged = true;
  r.diverged_at_s = 6.0725;
  r.rms_error = {1e-300, 5e-324, 0.1, 0.2, 0.30000000000000004, 12.0};
  r.dob_rms_error.fill(std::numeric_limits<double>::quiet_NaN());
  r.energy_electric_J = std::numeric_limits<double>::infinity();
  r.control_tv_per_s = {1.4e7, 0.0, -0.0, 3.14159};
  return r;
}

TEST(CompareResultsCsv, RoundTripIsBitExactIncludingNanAndSubnormals) {
  const RunResult r = example();
  const std::string text = results_csv({r, r});
  const std::vector<RunResult> back = parse_results_csv(text, "mem");
  ASSERT_EQ(back.size(), 2U);
  EXPECT_EQ(results_csv(back), text);
  EXPECT_EQ(back[0].seed, r.seed);
  EXPECT_EQ(back[0].job, r.job);
  EXPECT_EQ(back[0].mass_factor, r.mass_factor);
  EXPECT_EQ(back[0].rms_error, r.rms_error);
  EXPECT_TRUE(std::isnan(back[0].dob_rms_error[3]));
  EXPECT_TRUE(std::isinf(back[0].energy_electric_J));
  EXPECT_TRUE(back[0].diverged);
  EXPECT_EQ(back[0].scenario, "hover-storm");
}

TEST(CompareResultsCsv, HeaderNamesCarryUnits) {
  const std::string h = results_csv_header();
  for (const char* column : {"rms_error_roll_rad", "max_abs_error_z_m", "dob_rms_error_yaw_Nm", "eta_hat_final_x_N",
                             "control_tv_U4_N_per_s", "energy_aero_J", "energy_electric_J", "saturated_fraction"}) {
    EXPECT_NE(h.find(column), std::string::npos) << column;
  }
}

TEST(CompareResultsCsv, MalformedFilesNameTheLineAndColumn) {
  const std::string good = results_csv({example()});
  EXPECT_THROW((void)parse_results_csv("a,b\n", "f"), std::runtime_error);
  std::string short_row = good.substr(0, good.rfind(','));  // last field dropped
  try {
    (void)parse_results_csv(short_row + "\n", "f.csv");
    FAIL() << "accepted a short row";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("f.csv:2"), std::string::npos) << e.what();
  }
  std::string bad_number = good;
  bad_number.replace(bad_number.find("400"), 3, "4x0");
  try {
    (void)parse_results_csv(bad_number, "f.csv");
    FAIL() << "accepted 4x0";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rate_hz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace windhover::sil
