// results.csv: one row per run, the columns of for_each_result_column(). Numbers are written as the
// shortest text that reads back to the same double (std::to_chars), so a CSV read back gives
// bit-identical values and a merged campaign reproduces the unsharded one exactly. NaN is "nan".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sil/compare/run_result.hpp"

namespace windhover::sil {

[[nodiscard]] std::string results_csv_header();
[[nodiscard]] std::string results_csv_row(const RunResult& result);
[[nodiscard]] std::string results_csv(const std::vector<RunResult>& results);  // header + rows

// Throws std::runtime_error naming the file, line and column on a malformed file (wrong header,
// wrong field count, a field that does not parse).
[[nodiscard]] std::vector<RunResult> read_results_csv(const std::filesystem::path& file);
[[nodiscard]] std::vector<RunResult> parse_results_csv(const std::string& text, const std::string& context);

}  // namespace windhover::sil
