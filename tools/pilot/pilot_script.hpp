// The script windhover-pilot plays (docs/pilot.md, "The SIL pilot"): one line per change of the
// sticks and switches, each applying from its time until the next.
//
//   # comment (also after a line's values)
//   TIME_S  CH1 CH2 ... CHn     channel values in microseconds, whole numbers 0..4095, 1 to 32 of them
//   TIME_S  failsafe            the last channels again, with the receiver's failsafe flag set
//   TIME_S  silent              nothing is sent (the receiver or its node gone)
//   TIME_S  end                 the script ends: the node exits (without it the last line holds
//                               until SIGINT/SIGTERM)
//
// Times in seconds from the start, 0 to 86400, strictly increasing; the first line at 0. Every
// error names the file, the line number and what is wrong.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace windhover::tools::pilot {

class ScriptError : public std::runtime_error {
 public:
  explicit ScriptError(const std::string& m) : std::runtime_error(m) {}
};

enum class StepKind : std::uint8_t { kChannels, kFailsafe, kSilent, kEnd };

struct ScriptStep {
  double time_s{0.0};
  StepKind kind{StepKind::kChannels};
  std::vector<std::uint16_t> channels;  // kChannels and kFailsafe (the last channels again)
  int line{0};
};

// Parses the script text; `name` is what errors call it (the file's path).
[[nodiscard]] std::vector<ScriptStep> parse_script(const std::string& text, const std::string& name);
// Reads and parses a file; ScriptError when it cannot be read or is malformed.
[[nodiscard]] std::vector<ScriptStep> load_script(const std::string& path);

// The step in force at t_s (the last one whose time is <= t_s); steps must not be empty.
[[nodiscard]] const ScriptStep& step_at(const std::vector<ScriptStep>& steps, double t_s);

}  // namespace windhover::tools::pilot
