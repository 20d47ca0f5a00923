// The files of a campaign folder and the merge of shard folders.
//
//   campaign.json  the spec, the number of flights and the shard ("0/1" for a whole campaign)
//   results.csv    one row per flight of this folder, in job order
//   summary.csv    per cell (whole campaigns only): report.hpp
//   table.md       the Markdown report (whole campaigns only)
//   figures/       one PNG per metric, drawn by tools/compare/plot_compare.py from summary.csv
// Every file is written to a temporary name and renamed, so a reader never sees half a file.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sil/compare/campaign.hpp"
#include "sil/compare/run_result.hpp"

namespace windhover::sil {

// A set of folders that are not the shards of one campaign; the message says what differs.
class MergeError : public std::runtime_error {
 public:
  explicit MergeError(const std::string& message) : std::runtime_error(message) {}
};

// Writes the folder; for a whole campaign (shard.count == 1) also summary.csv and table.md, and
// returns the Markdown report (empty for a shard). `results` must be this shard's, in job order.
std::string write_campaign(const std::filesystem::path& dir, const CampaignSpec& spec, const Shard& shard,
                           std::uint64_t total_jobs, const std::vector<RunResult>& results);

struct MergedCampaign {
  CampaignSpec spec;
  std::uint64_t jobs{0};
  std::vector<RunResult> results;  // every flight, in job order
};

// Reads shard folders and checks that they are shards 0..N-1 of one campaign (same spec, same N),
// that every flight 0..jobs-1 is there exactly once and in its shard, and that each row is the
// flight this version enumerates at its index. Throws MergeError (and std::runtime_error for
// unreadable files).
[[nodiscard]] MergedCampaign read_shards(const std::vector<std::filesystem::path>& dirs);

// Runs /usr/bin/python3 tools/compare/plot_compare.py on the folder. Returns "" on success, else
// why not (for a warning: the campaign itself is fine without figures).
[[nodiscard]] std::string draw_figures(const std::filesystem::path& dir);

}  // namespace windhover::sil
