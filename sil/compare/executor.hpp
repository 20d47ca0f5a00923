// Runs a campaign's jobs on a pool of threads. Workers take the next job index from a shared
// counter and store each result at its job's position, so the output is in job order whatever the
// threads did; the first exception stops the pool and is rethrown to the caller.
// The progress bar (stderr) redraws at most 5 times a second and appears only once a run has
// taken 2 s, or at once when forced.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "sil/compare/campaign.hpp"
#include "sil/compare/run_result.hpp"

namespace windhover::sil {

enum class ProgressMode : std::uint8_t { kOff, kAuto, kForced };

// std::thread::hardware_concurrency(), at least 1.
[[nodiscard]] unsigned default_thread_count();

[[nodiscard]] std::vector<RunResult> run_jobs(const std::vector<Job>& jobs,
                                              const std::function<RunResult(const Job&)>& run, unsigned threads,
                                              ProgressMode progress);

}  // namespace windhover::sil
