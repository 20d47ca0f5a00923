// The comparison campaign: jobs, draws, reproducibility from the seed, sharding and merging.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sil/compare/campaign.hpp"
#include "sil/compare/executor.hpp"
#include "sil/compare/outputs.hpp"
#include "sil/compare/report.hpp"
#include "sil/compare/results_csv.hpp"

namespace windhover::sil {
namespace {

namespace fs = std::filesystem;

// Small but with every controller, both airframes, two rates, a randomized and a deterministic
// scenario and three Monte Carlo runs: 60 flights of 6 s (metrics over the last 1 s of hover).
CampaignSpec small_campaign() {
  CampaignSpec spec;
  spec.seed = 7;
  spec.runs = 3;
  spec.scenarios = {"hover", "step"};
  spec.airframes = {"iris", "os4"};
  spec.rates = {"400", "1000"};
  spec.duration_s = 6.0;
  return spec;
}

std::vector<RunResult> fly(const CampaignSpec& spec, unsigned threads, const Shard& shard = Shard{}) {
  const Resources resources = load_resources(spec);
  std::vector<Job> jobs;
  for (const Job& j : enumerate_jobs(spec)) {
    if (shard.contains(j.index)) {
      jobs.push_back(j);
    }
  }
  return run_jobs(
      jobs, [&](const Job& j) { return run_job(j, resources, spec); }, threads, ProgressMode::kOff);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() /
      ("windhover_compare_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(CompareCampaign, JobsCoverTheMatrixAndFlyDeterministicScenariosOnce) {
  const CampaignSpec spec = small_campaign();
  const std::vector<Job> jobs = enumerate_jobs(spec);
  // hover: 3 runs x 2 airframes x 2 rates x 5 controllers; step (deterministic): run 0 only.
  EXPECT_EQ(jobs.size(), 3U * 2U * 2U * kAllControllers.size() + 2U * 2U * kAllControllers.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(jobs[i].index, i);
    if (jobs[i].scenario->name == "step") {
      EXPECT_EQ(jobs[i].run, 0U);
    }
  }
}

TEST(CompareCampaign, PaperFliesOnlyTheIrisAndNativeAddsItsOwnRate) {
  CampaignSpec spec;
  spec.runs = 2;
  spec.scenarios = {"paper", "hover"};
  const std::vector<double> paper = resolve_rates(spec, find_comparison_scenario("paper"));
  const std::vector<double> hover = resolve_rates(spec, find_comparison_scenario("hover"));
  EXPECT_EQ(paper, (std::vector<double>{400.0, 1000.0, 5000.0}));
  EXPECT_EQ(hover, (std::vector<double>{400.0, 1000.0}));  // native is 1000 there: not twice
  for (const Job& j : enumerate_jobs(spec)) {
    if (j.scenario->name == "paper") {
      EXPECT_EQ(j.airframe, "iris");
      EXPECT_EQ(j.run, 0U);
    }
  }
  spec.airframes = {"os4"};
  spec.scenarios = {"paper"};
  EXPECT_THROW((void)enumerate_jobs(spec), std::invalid_argument);
}

TEST(CompareCampaign, DrawsDependOnlyOnTheCampaignSeedAndTheRunIndex) {
  const RunDraw a = draw_run(7, 4);
  const RunDraw b = draw_run(7, 4);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.thrust_margin, b.thrust_margin);
  EXPECT_NE(draw_run(7, 5).seed, a.seed);
  EXPECT_NE(draw_run(8, 4).seed, a.seed);
  for (std::uint64_t run = 0; run < 200; ++run) {
    const RunDraw d = draw_run(1, run);
    for (const double f : {d.mass, d.inertia_x, d.inertia_y, d.inertia_z}) {
      EXPECT_GE(f, kMassInertiaMin);
      EXPECT_LE(f, kMassInertiaMax);
    }
    EXPECT_GE(d.motor_time_constant, kMotorTimeConstantMin);
    EXPECT_LE(d.motor_time_constant, kMotorTimeConstantMax);
    EXPECT_GE(d.thrust_margin, kThrustMarginMin);
    EXPECT_LE(d.thrust_margin, kThrustMarginMax);
  }
}

// One job flown alone, out of order, gives the row it has in the whole campaign.
TEST(CompareCampaign, AJobAloneGivesItsRowInTheWholeCampaign) {
  CampaignSpec spec = small_campaign();
  spec.scenarios = {"mass-inertia"};
  spec.airframes = {"os4"};
  spec.rates = {"400"};
  const std::vector<RunResult> all = fly(spec, 2);
  const std::vector<Job> jobs = enumerate_jobs(spec);
  const Resources resources = load_resources(spec);
  const Job& last = jobs.back();
  ASSERT_EQ(last.run, 2U);
  const RunResult alone = run_job(last, resources, spec);
  EXPECT_EQ(results_csv_row(alone), results_csv_row(all.back()));
  // The draw was used: run 2's mass factor is its draw's.
  EXPECT_EQ(alone.mass_factor, draw_run(spec.seed, 2).mass);
}

TEST(CompareCampaign, SmallCampaignIsReproducibleBitForBitFromItsSeed) {
  const CampaignSpec spec = small_campaign();
  const std::vector<RunResult> two_threads = fly(spec, 2);
  const std::vector<RunResult> one_thread = fly(spec, 1);
  const std::string csv = results_csv(two_threads);
  EXPECT_EQ(csv, results_csv(one_thread));
  TableContext ctx;
  ctx.seed = spec.seed;
  ctx.runs = spec.runs;
  ctx.controllers = {"asmc-dob", "asmc", "smc", "smc-bl", "pid"};
  EXPECT_EQ(markdown_report(aggregate(two_threads), ctx), markdown_report(aggregate(one_thread), ctx));
  EXPECT_EQ(summary_csv(aggregate(two_threads)), summary_csv(aggregate(one_thread)));

  // Runs differ from each other (turbulence seeds), and another campaign seed changes them.
  const auto hover_iris_pid_run = [](const std::vector<RunResult>& rs, std::uint64_t run) {
    return *std::find_if(rs.begin(), rs.end(), [&](const RunResult& r) {
      return r.scenario == "hover" && r.airframe == "iris" && r.rate_hz == 1000.0 && r.controller == "pid" &&
             r.run == run;
    });
  };
  EXPECT_NE(hover_iris_pid_run(two_threads, 0).position_rms_m, hover_iris_pid_run(two_threads, 1).position_rms_m);
  CampaignSpec other = spec;
  other.seed = 8;
  EXPECT_NE(results_csv(fly(other, 2)), csv);
}

TEST(CompareCampaign, ShardedAndMergedFilesEqualTheUnshardedRun) {
  const CampaignSpec spec = small_campaign();
  const std::uint64_t total = enumerate_jobs(spec).size();
  const fs::path whole = scratch("whole");
  (void)write_campaign(whole, spec, Shard{}, total, fly(spec, 2));

  std::vector<fs::path> shards;
  for (std::uint64_t i = 0; i < 3; ++i) {
    const Shard shard{i, 3};
    shards.push_back(scratch("shard" + std::to_string(i)));
    const std::string table = write_campaign(shards.back(), spec, shard, total, fly(spec, 1, shard));
    EXPECT_TRUE(table.empty());  // a shard has no table
    EXPECT_FALSE(fs::exists(shards.back() / "summary.csv"));
  }
  std::reverse(shards.begin(), shards.end());  // the order of the folders does not matter
  const MergedCampaign merged = read_shards(shards);
  const fs::path out = scratch("merged");
  (void)write_campaign(out, merged.spec, Shard{}, merged.jobs, merged.results);
  for (const char* file : {"results.csv", "summary.csv", "table.md", "campaign.json"}) {
    EXPECT_EQ(slurp(out / file), slurp(whole / file)) << file;
    EXPECT_FALSE(slurp(out / file).empty()) << file;
  }
  for (const fs::path& d : shards) {
    fs::remove_all(d);
  }
  fs::remove_all(whole);
  fs::remove_all(out);
}

TEST(CompareCampaign, MergeRejectsIncompleteOrMixedShards) {
  CampaignSpec spec = small_campaign();
  spec.scenarios = {"step"};
  spec.airframes = {"os4"};
  spec.rates = {"400"};
  spec.duration_s = 1.0;
  const std::uint64_t total = enumerate_jobs(spec).size();
  const fs::path a = scratch("a");
  const fs::path b = scratch("b");
  const fs::path c = scratch("c");
  (void)write_campaign(a, spec, Shard{0, 2}, total, fly(spec, 1, Shard{0, 2}));
  (void)write_campaign(b, spec, Shard{1, 2}, total, fly(spec, 1, Shard{1, 2}));
  CampaignSpec other = spec;
  other.seed = 99;
  (void)write_campaign(c, other, Shard{1, 2}, total, fly(other, 1, Shard{1, 2}));

  EXPECT_NO_THROW((void)read_shards({a, b}));
  const auto message = [](const std::vector<fs::path>& dirs) {
    try {
      (void)read_shards(dirs);
    } catch (const MergeError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({a}).find("shards missing: 1/2"), std::string::npos) << message({a});
  EXPECT_NE(message({a, a}).find("both shard 0/2"), std::string::npos) << message({a, a});
  EXPECT_NE(message({a, c}).find("different campaigns"), std::string::npos) << message({a, c});

  // A shard whose results lost a row.
  std::string rows = slurp(b / "results.csv");
  rows = rows.substr(0, rows.find('\n') + 1);  // header only
  std::ofstream(b / "results.csv", std::ios::binary) << rows;
  EXPECT_NE(message({a, b}).find("missing"), std::string::npos) << message({a, b});
  for (const fs::path& d : {a, b, c}) {
    fs::remove_all(d);
  }
}

}  // namespace
}  // namespace windhover::sil
