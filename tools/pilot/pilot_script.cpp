#include "tools/pilot/pilot_script.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace windhover::tools::pilot {
namespace {

[[noreturn]] void fail(const std::string& name, int line, const std::string& what) {
  throw ScriptError("script " + name + " line " + std::to_string(line) + ": " + what);
}

}  // namespace

std::vector<ScriptStep> parse_script(const std::string& text, const std::string& name) {
  std::vector<ScriptStep> steps;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::size_t hash = raw.find('#');
    std::istringstream words(hash == std::string::npos ? raw : raw.substr(0, hash));
    std::string word;
    if (!(words >> word)) {
      continue;  // blank or comment
    }
    if (!steps.empty() && steps.back().kind == StepKind::kEnd) {
      fail(name, line, "nothing may follow the 'end' line (line " + std::to_string(steps.back().line) + ")");
    }
    ScriptStep step;
    step.line = line;
    char* end = nullptr;
    errno = 0;
    step.time_s = std::strtod(word.c_str(), &end);
    if (*end != '\0' || errno == ERANGE || !std::isfinite(step.time_s)) {
      fail(name, line, "the time '" + word + "' is not a number of seconds");
    }
    if (step.time_s < 0.0 || step.time_s > 86400.0) {
      fail(name, line, "the time " + word + " s is outside [0, 86400]");
    }
    if (steps.empty() && step.time_s != 0.0) {
      fail(name, line, "the first line must be at time 0 (it says what is sent from the start), not " + word);
    }
    if (!steps.empty() && !(step.time_s > steps.back().time_s)) {
      fail(name, line,
           "the time " + word + " s does not come after the previous line's (line " +
               std::to_string(steps.back().line) + ")");
    }
    std::vector<std::string> rest;
    while (words >> word) {
      rest.push_back(word);
    }
    if (rest.empty()) {
      fail(name, line, "a time needs channel values in microseconds, or failsafe, silent or end after it");
    }
    if (rest[0] == "failsafe" || rest[0] == "silent" || rest[0] == "end") {
      if (rest.size() != 1) {
        fail(name, line, "'" + rest[0] + "' takes nothing after it");
      }
      step.kind = rest[0] == "failsafe" ? StepKind::kFailsafe
                  : rest[0] == "silent" ? StepKind::kSilent
                                        : StepKind::kEnd;
      if (step.kind == StepKind::kFailsafe) {
        const ScriptStep* last = nullptr;
        for (const ScriptStep& s : steps) {
          if (s.kind == StepKind::kChannels) {
            last = &s;
          }
        }
        if (last == nullptr) {
          fail(name, line, "'failsafe' repeats the last channel values, and no line before it has any");
        }
        step.channels = last->channels;
      }
    } else {
      if (rest.size() > 32) {
        fail(name, line, std::to_string(rest.size()) + " channels; RCInput carries at most 32");
      }
      for (std::size_t i = 0; i < rest.size(); ++i) {
        char* e = nullptr;
        errno = 0;
        const long v = std::strtol(rest[i].c_str(), &e, 10);
        if (*e != '\0' || errno == ERANGE || v < 0 || v > 4095) {
          fail(name, line,
               "channel " + std::to_string(i + 1) + " = '" + rest[i] +
                   "' is not a whole number of microseconds in [0, 4095] (or failsafe, silent, end)");
        }
        step.channels.push_back(static_cast<std::uint16_t>(v));
      }
    }
    steps.push_back(std::move(step));
  }
  if (steps.empty()) {
    throw ScriptError("script " + name + ": no lines (a line is: TIME_S CH1 CH2 ..., in microseconds)");
  }
  return steps;
}

std::vector<ScriptStep> load_script(const std::string& path) {
  std::ifstream f(path);
  if (!f) {
    throw ScriptError("cannot read the script " + path + ": " + std::strerror(errno));
  }
  std::ostringstream text;
  text << f.rdbuf();
  return parse_script(text.str(), path);
}

const ScriptStep& step_at(const std::vector<ScriptStep>& steps, double t_s) {
  std::size_t i = 0;
  while (i + 1 < steps.size() && steps[i + 1].time_s <= t_s) {
    ++i;
  }
  return steps[i];
}

}  // namespace windhover::tools::pilot
