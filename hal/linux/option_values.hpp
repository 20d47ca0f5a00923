// Command-line values of the Linux programs (windhover-fc, windhover-sim, windhover-pilot,
// windhover-param): a number in a range and a whole number in a range, with the messages every
// program prints alike (tests/cli/bad_input.tsv): "--x expects a number, got 'y'",
// "--x = 9 is out of range [1, 5]", "--x expects a whole number, got '1.5'". `Error` is the
// program's usage-error exception (constructed from the message).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace windhover::hal::posix {

template <typename Error>
[[nodiscard]] double option_number(const std::string& option, const std::string& text, double min, double max) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    throw Error(option + " expects a number, got '" + text + "'");
  }
  if (v < min || v > max) {
    char range[96];
    std::snprintf(range, sizeof range, "[%g, %g]", min, max);
    throw Error(option + " = " + text + " is out of range " + range);
  }
  return v;
}

template <typename Error>
[[nodiscard]] int option_whole(const std::string& option, const std::string& text, int min, int max) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v != std::floor(v)) {
    throw Error(option + " expects a whole number, got '" + text + "'");
  }
  return static_cast<int>(option_number<Error>(option, text, min, max));
}

}  // namespace windhover::hal::posix
