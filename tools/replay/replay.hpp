// windhover-replay's core (docs/ulog.md, "Replay"): the flight loop of a windhover-fc ULog file,
// rebuilt from its parameters and settings and stepped on memory HAL parts (hal/memory) at the
// logged step times with the logged inputs (windhover_fc_input, boards/linux/fc_step_inputs.hpp);
// every field of every windhover_fc_step message is compared with what the replayed loop computes,
// bit for bit (float bit patterns, so -0 differs from 0 and a NaN from any other NaN's pattern).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "tools/replay/ulog_reader.hpp"

namespace windhover::replay {

struct ReplayDifference {
  std::size_t step{0};  // the windhover_fc_input message, from 0
  std::uint64_t step_time_ns{0};
  std::size_t flown_step{0};  // the windhover_fc_step message, from 0
  std::string field;
  std::string logged;
  std::string replayed;
};

struct ReplayReport {
  std::string error;         // not empty: the log cannot be replayed (nothing was compared)
  std::size_t steps{0};      // steps replayed (windhover_fc_input messages)
  std::size_t compared{0};   // flown steps compared (windhover_fc_step messages)
  std::size_t differing{0};  // steps with at least one field that differs (output, or the replayed estimate)
  std::optional<ReplayDifference> first;
  [[nodiscard]] bool identical() const { return error.empty() && differing == 0; }
};

// Replays `log`; with `csv` not null writes every replayed flown step there (the columns of
// windhover-fc's CSV log, floats with 9 significant digits: each reads back to its bits).
[[nodiscard]] ReplayReport replay_log(const UlogFile& log, std::FILE* csv);

// The report as windhover-replay prints it (one line, no newline).
[[nodiscard]] std::string describe(const ReplayReport& r);

}  // namespace windhover::replay
