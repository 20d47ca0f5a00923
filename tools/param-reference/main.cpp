// windhover-param-reference: prints the parameter reference (docs/parameters-reference.md) made
// from the nodes' own tables, or writes it to --output FILE.
//   windhover-param-reference [--output FILE]
// Exit 0 written, 1 a parameter without exactly one description or a file that cannot be
// written, 2 bad arguments.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "tools/param-reference/reference.hpp"

namespace {

constexpr const char* kUsage = "usage: windhover-param-reference [--output FILE]";

// Writes the whole text or says why not.
bool write_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::fprintf(stderr, "windhover-param-reference: cannot write %s: %s\n", path.c_str(), std::strerror(errno));
    return false;
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::fprintf(stderr, "windhover-param-reference: cannot write %s: %s\n", path.c_str(), std::strerror(errno));
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::string output;
  if (args.size() == 2 && args[0] == "--output" && !args[1].empty()) {
    output = args[1];
  } else if (!args.empty() && args[0] == "--output") {
    std::fprintf(stderr, "windhover-param-reference: --output needs a file name; %s\n", kUsage);
    return 2;
  } else if (!args.empty()) {
    std::fprintf(stderr, "windhover-param-reference: unknown argument '%s'; %s\n", args[0].c_str(), kUsage);
    return 2;
  }
  std::vector<std::string> errors;
  std::string text;
  try {
    text = windhover::tools::render_reference(errors);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "windhover-param-reference: %s\n", e.what());
    return 1;
  }
  if (!errors.empty()) {
    for (const std::string& e : errors) {
      std::fprintf(stderr, "windhover-param-reference: %s\n", e.c_str());
    }
    std::fprintf(stderr,
                 "windhover-param-reference: %zu parameter(s) without exactly one description; nothing written\n",
                 errors.size());
    return 1;
  }
  if (output.empty()) {
    std::fputs(text.c_str(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  return write_file(output, text) ? 0 : 1;
}
