// Command line of windhover-compare. Parsing is separate from running so that every bad input is
// tested: each error is a UsageError (sil/sim/sim_options.hpp) whose message names the option, the
// bad value and the allowed values; main() prints it and exits with status 2.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sil/compare/campaign.hpp"
#include "sil/compare/executor.hpp"
#include "sil/sim/sim_options.hpp"

namespace windhover::sil {

enum class CompareMode : std::uint8_t { kRun, kMerge, kHelp, kList };

struct CompareOptions {
  CompareMode mode{CompareMode::kRun};
  CampaignSpec campaign;  // scenarios always filled in (all of them by default)
  Shard shard;
  std::string out_dir;
  std::vector<std::string> inputs;  // merge: the shards' output folders
  unsigned threads{0};              // 0: default_thread_count()
  ProgressMode progress{ProgressMode::kAuto};
  bool plots{true};
};

// Throws UsageError.
[[nodiscard]] CompareOptions parse_compare_options(const std::vector<std::string>& args);

[[nodiscard]] std::string compare_usage();

}  // namespace windhover::sil
