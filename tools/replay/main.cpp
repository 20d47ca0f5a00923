// windhover-replay: feeds a windhover-fc ULog file's logged inputs back through the flight loop
// and compares what it computes with what the flight logged, bit for bit (docs/ulog.md, "Replay").
//
//   windhover-replay LOG.ulg [--out REPLAYED.csv]
//
// Exit status: 0 bit-identical, 1 a difference (the first one is printed), 2 the log cannot be
// replayed (not a ULog file, truncated, written by a windhover-fc without the input topics, with
// another build's parameters) or a bad command line.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "tools/replay/replay.hpp"
#include "tools/replay/ulog_reader.hpp"

namespace {

constexpr const char* kUsage =
    "usage: windhover-replay LOG.ulg [--out REPLAYED.csv]\n"
    "  Replays a windhover-fc ULog file (written with --log FILE.csv: FILE.ulg) through this build's\n"
    "  flight loop with the logged inputs, parameters and settings, and compares every field of\n"
    "  windhover_fc_step bit for bit (docs/ulog.md, \"Replay\").\n"
    "  --out FILE   write the replayed flown steps as CSV (windhover-fc's CSV columns)\n"
    "Exit status: 0 bit-identical, 1 a difference (the first is printed), 2 the log cannot be replayed.\n";

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::string log_path;
  std::string out_path;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--out") {
      if (i + 1 == args.size()) {
        std::fprintf(stderr, "windhover-replay: --out needs a value (the CSV file to write)\n");
        return 2;
      }
      out_path = args[++i];
    } else if (a.size() > 1 && a[0] == '-') {
      std::fprintf(stderr, "windhover-replay: unknown option '%s'; see --help\n", a.c_str());
      return 2;
    } else if (!log_path.empty()) {
      std::fprintf(stderr, "windhover-replay: one log at a time: '%s' and '%s' given\n", log_path.c_str(), a.c_str());
      return 2;
    } else {
      log_path = a;
    }
  }
  if (log_path.empty()) {
    std::fprintf(stderr, "windhover-replay: give the ULog file to replay; see --help\n");
    return 2;
  }
  std::string error;
  const std::optional<windhover::replay::UlogFile> log = windhover::replay::read_ulog(log_path, error);
  if (!log) {
    std::fprintf(stderr, "windhover-replay: %s\n", error.c_str());
    return 2;
  }
  std::FILE* csv = nullptr;
  if (!out_path.empty()) {
    csv = std::fopen(out_path.c_str(), "w");
    if (csv == nullptr) {
      std::fprintf(stderr, "windhover-replay: cannot create --out %s: %s\n", out_path.c_str(), std::strerror(errno));
      return 2;
    }
  }
  const windhover::replay::ReplayReport r = windhover::replay::replay_log(*log, csv);
  if (csv != nullptr) {
    std::fclose(csv);
    if (!r.error.empty()) std::remove(out_path.c_str());  // nothing half-written
  }
  if (!r.error.empty()) {
    std::fprintf(stderr, "windhover-replay: %s: %s\n", log_path.c_str(), r.error.c_str());
    return 2;
  }
  std::printf("windhover-replay: %s: %s\n", log_path.c_str(), windhover::replay::describe(r).c_str());
  return r.identical() ? 0 : 1;
}
