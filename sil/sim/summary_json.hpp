// summary.json: the machine-readable result of one run (keys documented in docs/flying.md, "windhover-sim").
#pragma once

#include <nlohmann/json.hpp>

#include "sil/sim/closed_loop.hpp"

namespace windhover::sil {

[[nodiscard]] nlohmann::json summary_to_json(const Summary& summary);

// "" when the summary has metrics; otherwise why it has none (the table and summary.json say it).
[[nodiscard]] std::string metrics_absent_reason(const Summary& summary);

// The human-readable table windhover-sim prints at the end of a run.
[[nodiscard]] std::string summary_table(const Summary& summary);

}  // namespace windhover::sil
