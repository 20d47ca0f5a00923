// Bad input to windhover-sim: each option and gain-file problem gives one message that names the
// problem and the fix.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "sil/config/airframe.hpp"
#include "sil/sim/closed_loop.hpp"
#include "sil/sim/gain_file.hpp"
#include "sil/sim/sim_options.hpp"

namespace windhover::sil {
namespace {

std::string usage_error(const std::vector<std::string>& args) {
  try {
    (void)parse_sim_options(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

struct BadOption {
  std::vector<std::string> args;
  const char* expected;
};

class SimOptionErrors : public ::testing::TestWithParam<BadOption> {};

TEST_P(SimOptionErrors, NameTheProblem) {
  const std::string message = usage_error(GetParam().args);
  EXPECT_NE(message.find(GetParam().expected), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Table, SimOptionErrors,
    ::testing::Values(
        BadOption{{"--scenario", "paper"}, "--out DIR is required"},
        BadOption{{"--out", "x", "--bogus"}, "unknown option '--bogus'; see --help"},
        BadOption{{"--out", "x", "--rate-hz"}, "--rate-hz needs a value"},
        BadOption{{"--out", "x", "--rate-hz", "fast"}, "--rate-hz expects a number, got 'fast'"},
        BadOption{{"--out", "x", "--rate-hz", "5"}, "--rate-hz = 5 is out of range [10, 1e+06]"},
        BadOption{{"--out", "x", "--duration-s", "1e9"}, "--duration-s = 1e9 is out of range"},
        BadOption{{"--out", "x", "--seed", "-3"}, "--seed expects a whole number"},
        BadOption{{"--out", "x", "--scenario", "loop"}, "unknown scenario 'loop'; known scenarios: paper, hover"},
        BadOption{{"--out", "x", "--fidelity", "high"}, "--fidelity = 'high' is not one of: nominal, full"},
        BadOption{{"--out", "x", "--substeps", "2.5"}, "--substeps expects a whole number"},
        BadOption{{"--out", "x", "--delay-steps", "65"}, "--delay-steps = 65 is out of range [0, 64]"},
        BadOption{{"--out", "x", "--state-source", "estimate", "--delay-steps", "2"},
                  "--noise and --delay-steps act on the true state"},
        BadOption{{"--out", "x", "--preflight-s", "3"}, "add --state-source estimate"},
        BadOption{{"--out", "x", "--state-source", "estimate", "--sensor-fault", "gnss:melt:3"},
                  "--sensor-fault gnss:melt:3: KIND = 'melt' is not one of: stuck, lost, offset, noise"},
        BadOption{{"--out", "x", "--state-source", "estimate", "--sensor-fault", "gnss:lost:-1"},
                  "--sensor-fault gnss:lost:-1: START_S = -1 is out of range [0, 3600]"},
        BadOption{{"--out", "x", "--state-source", "estimate", "--sensor-fault", "a:b:1", "--sensor-fault", "a"},
                  "--sensor-fault a:b:1: SENSOR = 'a' is not one of"}),
    [](const ::testing::TestParamInfo<BadOption>& p) { return "case" + std::to_string(p.index); });

TEST(SimOptions, SensorFaultsParseIntoTheRun) {
  const SimOptions o = parse_sim_options({"--out", "d", "--state-source", "estimate", "--sensors", "indoor",
                                          "--sensor-fault", "ext:offset:10:0.5:0.25", "--sensor-fault", "baro:lost:3"});
  const RunConfig cfg = make_run_config(o);
  EXPECT_EQ(cfg.state_source, StateSource::kEstimate);
  EXPECT_EQ(cfg.sensors.profile, SensorProfile::kIndoor);
  EXPECT_EQ(cfg.sensors.faults[0].sensor, FaultSensor::kExt);
  EXPECT_EQ(cfg.sensors.faults[0].kind, FaultKind::kOffset);
  EXPECT_DOUBLE_EQ(cfg.sensors.faults[0].start_s, 10.0);
  EXPECT_DOUBLE_EQ(cfg.sensors.faults[0].duration_s, 0.5);
  EXPECT_DOUBLE_EQ(cfg.sensors.faults[0].magnitude, 0.25);
  EXPECT_EQ(cfg.sensors.faults[1].sensor, FaultSensor::kBaro);
  EXPECT_EQ(cfg.sensors.faults[1].kind, FaultKind::kLost);
  EXPECT_EQ(cfg.sensors.faults[2].kind, FaultKind::kNone);
  EXPECT_THROW((void)parse_sim_options({"--out", "d", "--state-source", "estimate", "--sensor-fault", "imu:lost:1",
                                        "--sensor-fault", "imu:lost:2", "--sensor-fault", "imu:lost:3",
                                        "--sensor-fault", "imu:lost:4", "--sensor-fault", "imu:lost:5"}),
               UsageError);
}

TEST(SimOptions, DefaultsAndOverridesParse) {
  const SimOptions o = parse_sim_options({"--out", "d", "--scenario", "figure8", "--rate-hz", "400", "--seed", "7"});
  EXPECT_EQ(o.scenario, "figure8");
  EXPECT_EQ(o.out_dir, "d");
  EXPECT_EQ(o.rate_hz.value(), 400.0);
  EXPECT_EQ(o.seed, 7U);
  EXPECT_FALSE(o.duration_s.has_value());
}

std::string gains_error(const std::string& json) {
  try {
    (void)parse_gains(parse_json_text(json, "gains 'test.json'"), "gains 'test.json'");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(GainFile, UnknownKeyIsNamedWithASuggestion) {
  const std::string m = gains_error(R"({"roll": {"c11": 3}})");
  EXPECT_NE(m.find("gains 'test.json': unknown key 'roll.c11'"), std::string::npos) << m;
  EXPECT_NE(m.find("roll.c1"), std::string::npos) << m;
}

TEST(GainFile, OutOfRangeValueNamesKeyAndRange) {
  const std::string m = gains_error(R"({"z": {"adaptation": {"eta_max": -1}}})");
  EXPECT_NE(m.find("key 'z.adaptation.eta_max' = -1 is out of range [0, 100000]"), std::string::npos) << m;
}

TEST(GainFile, BadChoiceListsTheChoices) {
  const std::string m = gains_error(R"({"yaw": {"switching": "smooth"}})");
  EXPECT_NE(m.find("\"sgn\", \"sat\", \"tanh\""), std::string::npos) << m;
}

TEST(GainFile, InconsistentBoundsAreRejected) {
  const std::string m = gains_error(R"({"x": {"adaptation": {"theta_min_ratio": 3, "theta_max_ratio": 2}}})");
  EXPECT_NE(m.find("x.adaptation.theta_min_ratio"), std::string::npos) << m;
}

TEST(GainFile, PartialFileKeepsThePaperDefaults) {
  const GainSet g = parse_gains(parse_json_text(R"({"roll": {"h": 1.5}, "observer": {"enabled": false}})", "t"), "t");
  EXPECT_FLOAT_EQ(g.config.channel[control::kRoll].h, 1.5F);
  EXPECT_FLOAT_EQ(g.config.channel[control::kPitch].h, 20.0F);
  EXPECT_FALSE(g.config.observer.enabled);
}

TEST(GainFile, ShippedSetsLoad) {
  for (const char* name : {"paper", "iris", "os4"}) {
    EXPECT_NO_THROW((void)load_gains(find_gains(name))) << name;
  }
  try {
    (void)find_gains("nope");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("available: iris, os4, paper"), std::string::npos) << e.what();
  }
}

// An airframe file of the user's own: without --gains windhover-sim looks for the gain set named
// after it, and when there is none the message must say so and what to pass, not only that a
// gain set the user never named is missing.
TEST(SimOptions, OwnAirframeWithoutGainsSaysWhichGainsToPass) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "windhover_sim_input_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path own = dir / "my_quad.json";
  std::filesystem::copy_file(find_airframe("iris"), own, std::filesystem::copy_options::overwrite_existing);
  std::string message;
  try {
    (void)make_run_config(parse_sim_options({"--out", "d", "--scenario", "hover", "--airframe", own.string()}));
  } catch (const ConfigError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("--airframe " + own.string() + " has no gain set of its own"), std::string::npos) << message;
  EXPECT_NE(message.find("named after the airframe ('my_quad')"), std::string::npos) << message;
  EXPECT_NE(message.find("pass --gains NAME (iris, os4, paper) or --gains FILE.json"), std::string::npos) << message;
  // With the gains named it flies.
  const RunConfig cfg = make_run_config(
      parse_sim_options({"--out", "d", "--scenario", "hover", "--airframe", own.string(), "--gains", "iris"}));
  EXPECT_EQ(cfg.airframe_name, "my_quad");
  EXPECT_EQ(cfg.gains_name, "iris");
  // A gain set the user names and that is missing keeps the plain message.
  try {
    (void)make_run_config(parse_sim_options({"--out", "d", "--airframe", own.string(), "--gains", "nope"}));
    FAIL() << "no error for --gains nope";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gains 'nope' not found"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace windhover::sil
