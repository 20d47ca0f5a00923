// The comparison flown on the estimate (windhover-compare --state-source estimate): every
// controller on the on-board estimator fed by simulated raw sensors, one estimator and one seeded
// sensor set per flight.
//
// The campaign: the comparison's hover (30 s, gusts and light turbulence, 20 % heavier) on both
// airframes at 400 Hz, every controller, Monte Carlo runs 0..2 of campaign seed 1, indoor (motion
// capture) and outdoor (GNSS) sensors. Checked:
//   * it repeats bit for bit (another thread count, shards merged), and says what it flew on;
//   * no flight ends on an unflyable estimate, and the four controllers that fly hover on the truth
//     fly it to the end on the estimate too (smc, as on the truth, chatters or falls);
//   * docs/comparison.md's finding ("On the estimate", tools/compare/estimate-table), with bounds that the
//     measured figures clear by a wide margin:
//       indoor, true position error: asmc-dob < 0.5 x asmc        (measured about 0.29 x)
//       outdoor, the error the controller sees (against the estimate): asmc-dob < 0.95 x asmc
//                                                                 (measured 0.61 x Iris, 0.88 x OS4)
//       outdoor, true position error: within 5 % for the four that fly (the receiver's error, the
//                                     same for all, dominates it)
//       torque total variation: asmc-dob > 1.2 x asmc on both profiles (measured 1.3-1.7 x)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sil/compare/campaign.hpp"
#include "sil/compare/executor.hpp"
#include "sil/compare/outputs.hpp"
#include "sil/compare/report.hpp"
#include "sil/compare/results_csv.hpp"

namespace windhover::sil {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kSteps = 30U * 400U;  // 30 s at 400 Hz

CampaignSpec hover_on_the_estimate(SensorProfile sensors) {
  CampaignSpec spec;
  spec.seed = 1;
  spec.runs = 3;
  spec.scenarios = {"hover"};
  spec.airframes = {"iris", "os4"};
  spec.rates = {"400"};
  spec.state_source = StateSource::kEstimate;
  spec.sensors = sensors;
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

const std::vector<RunResult>& indoor() {
  static const std::vector<RunResult> r = fly(hover_on_the_estimate(SensorProfile::kIndoor), default_thread_count());
  return r;
}
const std::vector<RunResult>& outdoor() {
  static const std::vector<RunResult> r = fly(hover_on_the_estimate(SensorProfile::kOutdoor), default_thread_count());
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("windhover_compare_estimate_test_" +
                                   std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" + name);
  fs::remove_all(dir);
  return dir;
}

// Mean over the runs of one airframe and controller of a metric.
template <typename Metric>
double mean_of(const std::vector<RunResult>& rs, const std::string& airframe, const std::string& controller,
               Metric metric) {
  double sum = 0.0;
  int n = 0;
  for (const RunResult& r : rs) {
    if (r.airframe == airframe && r.controller == controller) {
      sum += metric(r);
      ++n;
    }
  }
  EXPECT_EQ(n, 3) << airframe << " " << controller;
  return n > 0 ? sum / n : std::nan("");
}

double torque_tv(const RunResult& r) { return r.control_tv_per_s[0] + r.control_tv_per_s[1] + r.control_tv_per_s[2]; }
double position(const RunResult& r) { return r.position_rms_m; }
double seen(const RunResult& r) { return r.seen_position_rms_m; }

TEST(CompareOnTheEstimate, RepeatsBitForBitWhateverTheThreadsAndSaysWhatItFlewOn) {
  const std::vector<RunResult> one_thread = fly(hover_on_the_estimate(SensorProfile::kIndoor), 1);
  EXPECT_EQ(results_csv(one_thread), results_csv(indoor()));
  for (const RunResult& r : indoor()) {
    EXPECT_EQ(r.state_source, "estimate");
    EXPECT_EQ(r.sensors, "indoor");
  }
  for (const RunResult& r : outdoor()) {
    EXPECT_EQ(r.sensors, "outdoor");
  }
  // The sensors are part of the flight: outdoor and indoor differ, and so do the runs.
  EXPECT_NE(indoor().front().position_rms_m, outdoor().front().position_rms_m);
  const std::string summary = summary_csv(aggregate(indoor()));
  EXPECT_NE(summary.find(",state_source,sensors,failsafe\n"), std::string::npos);
  EXPECT_NE(summary.find(",estimate,indoor,0\n"), std::string::npos);
}

TEST(CompareOnTheEstimate, ShardsMergeToTheUnshardedFiles) {
  const CampaignSpec spec = hover_on_the_estimate(SensorProfile::kIndoor);
  const std::uint64_t total = enumerate_jobs(spec).size();
  const fs::path whole = scratch("whole");
  (void)write_campaign(whole, spec, Shard{}, total, indoor());
  std::vector<fs::path> shards;
  for (std::uint64_t i = 0; i < 3; ++i) {
    shards.push_back(scratch("shard" + std::to_string(i)));
    (void)write_campaign(shards.back(), spec, Shard{i, 3}, total, fly(spec, 1, Shard{i, 3}));
  }
  const MergedCampaign merged = read_shards(shards);
  EXPECT_EQ(merged.spec, spec);
  const fs::path out = scratch("merged");
  (void)write_campaign(out, merged.spec, Shard{}, merged.jobs, merged.results);
  for (const char* file : {"results.csv", "summary.csv", "table.md", "campaign.json"}) {
    EXPECT_EQ(slurp(out / file), slurp(whole / file)) << file;
  }
  const std::string campaign = slurp(whole / "campaign.json");
  EXPECT_NE(campaign.find("\"state_source\": \"estimate\""), std::string::npos) << campaign;
  EXPECT_NE(campaign.find("\"sensors\": \"indoor\""), std::string::npos) << campaign;
  EXPECT_NE(slurp(whole / "table.md").find("on the estimate (indoor sensors)"), std::string::npos);

  // A shard flown on the other profile is another campaign.
  const fs::path other = scratch("outdoor");
  (void)write_campaign(other, hover_on_the_estimate(SensorProfile::kOutdoor), Shard{2, 3}, total,
                       fly(hover_on_the_estimate(SensorProfile::kOutdoor), 1, Shard{2, 3}));
  try {
    (void)read_shards({shards[0], shards[1], other});
    ADD_FAILURE() << "merged shards of an indoor and an outdoor campaign";
  } catch (const MergeError& e) {
    EXPECT_NE(std::string(e.what()).find("different campaigns"), std::string::npos) << e.what();
  }
  for (const fs::path& d : {whole, out, other, shards[0], shards[1], shards[2]}) {
    fs::remove_all(d);
  }
}

TEST(CompareOnTheEstimate, EveryControllerFliesHoverWithoutFailsafeOnBothAirframes) {
  for (const std::vector<RunResult>* flights : {&indoor(), &outdoor()}) {
    ASSERT_EQ(flights->size(), 3U * 2U * kAllControllers.size());
    for (const RunResult& r : *flights) {
      const std::string name = r.sensors + " " + r.airframe + " " + r.controller + " run " + std::to_string(r.run);
      EXPECT_FALSE(r.failsafe) << name;
      if (r.controller == "smc") {
        continue;  // diverges or chatters on the truth as well (hover_flight_test.cpp)
      }
      EXPECT_FALSE(r.diverged) << name << " at " << r.diverged_at_s << " s";
      EXPECT_EQ(r.steps, kSteps) << name;
      EXPECT_LT(r.saturated_fraction, 0.01) << name;
      // The estimate the controller flew on: finite, and within docs/estimator.md section 12's goals.
      EXPECT_LT(r.estimate_tilt_rms_rad, 0.5 * 3.141592653589793 / 180.0) << name;
      EXPECT_LT(r.estimate_velocity_rms_m_s, 0.1) << name;
      EXPECT_TRUE(std::isfinite(r.seen_position_rms_m)) << name;
      EXPECT_TRUE(std::isfinite(r.estimate_position_rms_m)) << name;
    }
  }
}

TEST(CompareOnTheEstimate, IndoorTheObserverStillCutsThePositionError) {
  for (const char* airframe : {"iris", "os4"}) {
    const double with = mean_of(indoor(), airframe, "asmc-dob", position);
    const double without = mean_of(indoor(), airframe, "asmc", position);
    EXPECT_LT(with, 0.5 * without) << airframe << ": asmc-dob " << with << " m, asmc " << without << " m";
    for (const char* baseline : {"smc-bl", "pid"}) {
      EXPECT_LT(with, 0.5 * mean_of(indoor(), airframe, baseline, position)) << airframe << " " << baseline;
    }
  }
}

TEST(CompareOnTheEstimate, OutdoorTheReceiverErrorDominatesButTheControllerStillTracksTheEstimateBetter) {
  for (const char* airframe : {"iris", "os4"}) {
    const double with = mean_of(outdoor(), airframe, "asmc-dob", position);
    for (const char* other : {"asmc", "smc-bl", "pid"}) {
      const double o = mean_of(outdoor(), airframe, other, position);
      EXPECT_LT(std::abs(with - o), 0.05 * o) << airframe << " " << other << ": " << with << " against " << o;
    }
    const double seen_with = mean_of(outdoor(), airframe, "asmc-dob", seen);
    const double seen_without = mean_of(outdoor(), airframe, "asmc", seen);
    EXPECT_LT(seen_with, 0.95 * seen_without) << airframe << ": " << seen_with << " against " << seen_without;
  }
}

TEST(CompareOnTheEstimate, TheObserverStillCostsChattering) {
  for (const std::vector<RunResult>* flights : {&indoor(), &outdoor()}) {
    for (const char* airframe : {"iris", "os4"}) {
      const double with = mean_of(*flights, airframe, "asmc-dob", torque_tv);
      const double without = mean_of(*flights, airframe, "asmc", torque_tv);
      EXPECT_GT(with, 1.2 * without) << flights->front().sensors << " " << airframe;
    }
  }
}

}  // namespace
}  // namespace windhover::sil
