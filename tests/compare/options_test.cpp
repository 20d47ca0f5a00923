// windhover-compare's command line: defaults and every kind of bad input (each a UsageError whose
// message names the option and the allowed values; main() exits with 2 on it).
#include <gtest/gtest.h>

#include <algorithm>

#include "sil/compare/options.hpp"

namespace windhover::sil {
namespace {

std::string error_of(const std::vector<std::string>& args) {
  try {
    (void)parse_compare_options(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CompareOptions, DefaultsAreTheWholeMatrix) {
  const CompareOptions o = parse_compare_options({"--out", "d"});
  EXPECT_EQ(o.mode, CompareMode::kRun);
  EXPECT_EQ(o.campaign.runs, 10U);
  EXPECT_EQ(o.campaign.seed, 1U);
  EXPECT_EQ(o.campaign.controllers.size(), kAllControllers.size());
  EXPECT_EQ(o.campaign.scenarios.size(), comparison_scenarios().size());
  EXPECT_EQ(o.campaign.airframes, (std::vector<std::string>{"iris", "os4"}));
  EXPECT_EQ(o.campaign.rates, (std::vector<std::string>{"400", "1000", "native"}));
  EXPECT_EQ(o.shard, Shard{});
  EXPECT_TRUE(o.plots);
  EXPECT_EQ(o.progress, ProgressMode::kAuto);
}

TEST(CompareOptions, ParsesEveryOption) {
  const CompareOptions o = parse_compare_options(
      {"--out",       "d",          "--runs",      "50",  "--seed",     "42",          "--controllers", "pid,asmc-dob",
       "--scenarios", "step,hover", "--airframes", "os4", "--rates",    "1000,native", "--duration-s",  "2.5",
       "--shard",     "3/8",        "--jobs",      "4",   "--progress", "--no-plots"});
  EXPECT_EQ(o.campaign.runs, 50U);
  EXPECT_EQ(o.campaign.seed, 42U);
  EXPECT_EQ(o.campaign.controllers, (std::vector<ControllerKind>{ControllerKind::kPid, ControllerKind::kAsmcDob}));
  EXPECT_EQ(o.campaign.scenarios, (std::vector<std::string>{"hover", "step"}));  // canonical order
  EXPECT_EQ(o.campaign.airframes, (std::vector<std::string>{"os4"}));
  EXPECT_EQ(o.campaign.duration_s, 2.5);
  EXPECT_EQ(o.shard, (Shard{3, 8}));
  EXPECT_EQ(o.threads, 4U);
  EXPECT_EQ(o.progress, ProgressMode::kForced);
  EXPECT_FALSE(o.plots);
  const CompareOptions m = parse_compare_options({"merge", "--out", "all", "s0", "s1"});
  EXPECT_EQ(m.mode, CompareMode::kMerge);
  EXPECT_EQ(m.inputs, (std::vector<std::string>{"s0", "s1"}));
}

struct BadCase {
  std::vector<std::string> args;
  std::string must_contain;
};

class CompareOptionsError : public ::testing::TestWithParam<BadCase> {};

TEST_P(CompareOptionsError, NamesTheOptionAndWhatIsAllowed) {
  const std::string message = error_of(GetParam().args);
  EXPECT_NE(message.find(GetParam().must_contain), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CompareOptionsError,
    ::testing::Values(
        BadCase{{"--runs", "1"}, "--out DIR is required"},
        BadCase{{"--out", "d", "--runs", "0"}, "--runs: '0' is not an integer in [1, 100000]"},
        BadCase{{"--out", "d", "--runs", "ten"}, "--runs: 'ten'"},
        BadCase{{"--out", "d", "--runs"}, "--runs needs a value"},
        BadCase{{"--out", "d", "--controllers", "lqr"},
                "--controllers: unknown controller 'lqr'; allowed: asmc-dob, asmc, smc, smc-bl, pid"},
        BadCase{{"--out", "d", "--controllers", "pid,pid"}, "'pid' is listed twice"},
        BadCase{{"--out", "d", "--controllers", "pid,"}, "--controllers: empty item"},
        BadCase{{"--out", "d", "--scenarios", "storm"}, "--scenarios: unknown scenario 'storm'; allowed: paper"},
        BadCase{{"--out", "d", "--rates", "5"},
                "--rates: rate '5' is neither a number of Hz in [10, 1000000] nor 'native'"},
        BadCase{{"--out", "d", "--rates", "fast"}, "--rates: rate 'fast'"},
        BadCase{{"--out", "d", "--duration-s", "0.1"}, "--duration-s: '0.1' is not a number of seconds in [0.5, 3600]"},
        BadCase{{"--out", "d", "--shard", "3/2"}, "--shard: '3/2' is not I/N with 0 <= I < N"},
        BadCase{{"--out", "d", "--shard", "1"}, "--shard: '1' is not I/N"},
        BadCase{{"--out", "d", "--shard", "0/0"}, "--shard: '0/0'"},
        BadCase{{"--out", "d", "--jobs", "0"}, "--jobs: '0' is not an integer in [1, 256]"},
        BadCase{{"--out", "d", "--frobnicate"}, "unknown option '--frobnicate'"},
        BadCase{{"merge", "--out", "d"}, "merge: give the output folders of the shards"},
        BadCase{{"merge", "--out", "d", "--runs", "3", "s0"}, "merge: unknown option '--runs'"},
        BadCase{{"--out", "d", "--state-source", "ekf"}, "--state-source: 'ekf' is not one of: truth, estimate"},
        BadCase{{"--out", "d", "--state-source", "estimate", "--sensors", "lab"},
                "--sensors: 'lab' is not one of: outdoor, indoor"},
        BadCase{{"--out", "d", "--sensors", "indoor"},
                "--sensors indoor applies to flights on the estimate; add --state-source estimate"},
        BadCase{{"--out", "d", "--sensors", "indoor", "--state-source", "truth"},
                "--sensors indoor applies to flights on the estimate"},
        BadCase{{"--out", "d", "--scenarios", "hover,noise-delay", "--state-source", "estimate"},
                "--scenarios: 'noise-delay' puts noise and delay on the true state"},
        BadCase{{"merge", "--out", "d", "--state-source", "estimate", "s0"},
                "merge: unknown option '--state-source'"}));

TEST(CompareOptions, StateSourceDefaultsToTheTruthAndTheEstimateDropsNoiseDelay) {
  const CompareOptions truth = parse_compare_options({"--out", "d"});
  EXPECT_EQ(truth.campaign.state_source, StateSource::kTruth);
  const CompareOptions outdoor = parse_compare_options({"--out", "d", "--state-source", "estimate"});
  EXPECT_EQ(outdoor.campaign.state_source, StateSource::kEstimate);
  EXPECT_EQ(outdoor.campaign.sensors, SensorProfile::kOutdoor);
  EXPECT_EQ(outdoor.campaign.runs, 10U);
  EXPECT_EQ(outdoor.campaign.scenarios.size(), comparison_scenarios().size() - 1);
  EXPECT_EQ(std::find(outdoor.campaign.scenarios.begin(), outdoor.campaign.scenarios.end(), "noise-delay"),
            outdoor.campaign.scenarios.end());
  const CompareOptions indoor = parse_compare_options(
      {"--out", "d", "--sensors", "indoor", "--state-source", "estimate", "--scenarios", "hover"});
  EXPECT_EQ(indoor.campaign.sensors, SensorProfile::kIndoor);
  EXPECT_EQ(indoor.campaign.scenarios, (std::vector<std::string>{"hover"}));
  EXPECT_NE(compare_usage().find("--state-source"), std::string::npos);
  EXPECT_NE(compare_usage().find("--sensors"), std::string::npos);
}

TEST(CompareOptions, HelpAndListNeedNoOutFolder) {
  EXPECT_EQ(parse_compare_options({"--help"}).mode, CompareMode::kHelp);
  EXPECT_EQ(parse_compare_options({"--list"}).mode, CompareMode::kList);
  const std::string usage = compare_usage();
  for (const char* option : {"--runs", "--seed", "--shard", "--jobs", "--progress", "merge"}) {
    EXPECT_NE(usage.find(option), std::string::npos) << option;
  }
}

}  // namespace
}  // namespace windhover::sil
