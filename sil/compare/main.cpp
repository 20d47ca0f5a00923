// windhover-compare: the paper's ASMC-DOB against its ablations and a PX4-style PID, side by side,
// over a Monte Carlo campaign (sil/compare/campaign.hpp). See --help.
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "sil/compare/campaign.hpp"
#include "sil/compare/executor.hpp"
#include "sil/compare/options.hpp"
#include "sil/compare/outputs.hpp"
#include "sil/config/json_fields.hpp"

namespace {

using namespace windhover::sil;

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

void list() {
  std::cout << "controllers:\n";
  for (const ControllerKind k : kAllControllers) {
    std::cout << "  " << controller_name(k) << ": " << controller_description(k) << "\n";
  }
  std::cout << "scenarios:\n";
  for (const ComparisonScenario& s : comparison_scenarios()) {
    std::cout << "  " << s.name << ": " << s.description << (s.randomized ? "" : " (deterministic: flown once)")
              << "\n";
  }
}

void finish(const std::filesystem::path& out, const std::string& table, bool plots) {
  std::cout << table;
  if (plots) {
    const std::string problem = draw_figures(out);
    if (!problem.empty()) {
      std::cerr << "windhover-compare: figures not drawn: " << problem << "\n";
    }
  }
  std::cout << "wrote " << (out / "results.csv").string() << ", summary.csv, table.md, campaign.json"
            << (plots ? " and figures/" : "") << " in " << out.string() << "\n";
}

// --out is created when the results are written, after the flights; check first that it can be,
// so that a typo does not cost a whole campaign (and nothing is created before the check).
void check_output_folder(const std::filesystem::path& out) {
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec)) {
    throw UsageError("--out " + out.string() + " exists and is not a folder");
  }
  std::filesystem::path ancestor = out;
  while (!ancestor.empty() && !std::filesystem::exists(ancestor, ec)) {
    ancestor = ancestor.has_parent_path() && ancestor.parent_path() != ancestor ? ancestor.parent_path()
                                                                                : std::filesystem::path(".");
  }
  if (!std::filesystem::is_directory(ancestor, ec) || access(ancestor.c_str(), W_OK) != 0) {
    throw UsageError("cannot create --out " + out.string() + ": " + ancestor.string() +
                     " is not a folder you can write to");
  }
}

int run(const CompareOptions& o) {
  const std::vector<Job> all = enumerate_jobs(o.campaign);
  const Resources resources = load_resources(o.campaign);
  std::vector<Job> mine;
  for (const Job& j : all) {
    if (o.shard.contains(j.index)) {
      mine.push_back(j);
    }
  }
  const unsigned threads = o.threads > 0 ? o.threads : default_thread_count();
  const ProgressMode progress =
      o.progress == ProgressMode::kAuto && isatty(STDERR_FILENO) == 0 ? ProgressMode::kOff : o.progress;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<RunResult> results = run_jobs(
      mine, [&](const Job& j) { return run_job(j, resources, o.campaign); }, threads, progress);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string table = write_campaign(o.out_dir, o.campaign, o.shard, all.size(), results);
  std::fprintf(stderr, "windhover-compare: %zu flights in %.1f s on %u threads\n", mine.size(), wall_s, threads);
  if (o.shard.count == 1) {
    finish(o.out_dir, table, o.plots);
  } else {
    std::cout << "shard " << o.shard.index << "/" << o.shard.count << ": wrote " << mine.size() << " of " << all.size()
              << " flights to " << o.out_dir << "; when every shard is done: windhover-compare merge --out DIR "
              << "SHARD_DIR...\n";
  }
  return 0;
}

int merge(const CompareOptions& o) {
  std::vector<std::filesystem::path> dirs(o.inputs.begin(), o.inputs.end());
  const MergedCampaign m = read_shards(dirs);
  const std::string table = write_campaign(o.out_dir, m.spec, Shard{}, m.jobs, m.results);
  finish(o.out_dir, table, o.plots);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CompareOptions options;
  try {
    options = parse_compare_options(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const UsageError& e) {
    std::cerr << "windhover-compare: " << e.what() << "\n";
    return kExitUsage;
  }
  try {
    if (options.mode == CompareMode::kRun || options.mode == CompareMode::kMerge) {
      check_output_folder(options.out_dir);
    }
  } catch (const UsageError& e) {
    std::cerr << "windhover-compare: " << e.what() << "\n";
    return kExitUsage;
  }
  try {
    switch (options.mode) {
      case CompareMode::kHelp:
        std::cout << compare_usage();
        return 0;
      case CompareMode::kList:
        list();
        return 0;
      case CompareMode::kMerge:
        return merge(options);
      case CompareMode::kRun:
        return run(options);
    }
  } catch (const ConfigError& e) {
    std::cerr << "windhover-compare: " << e.what() << "\n";
    return kExitUsage;
  } catch (const MergeError& e) {
    std::cerr << "windhover-compare: merge: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "windhover-compare: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "windhover-compare: cannot write the results: " << e.code().message() << " (" << e.path1().string()
              << "); give --out a folder you can write to\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "windhover-compare: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitFailure;
}
