// windhover-canping: CAN round-trip benchmark over SocketCAN.
//
// A responder echoes every frame with the ping id back with the echo id; the pinger sends N
// frames one at a time, waits for each echo, and prints min / median / p99 / max round-trip
// time in microseconds and the frame rate. By default one invocation forks the responder
// (two processes on one interface); --responder and --pinger run the halves separately, e.g. on
// two machines on one bus. Inside user-mode Linux: tools/vcan-run -- windhover-canping
//
// Exit status: 0 with every echo back, 1 when some were lost, 2 on bad arguments or when the
// CAN interface cannot be opened (the message says how to fix it).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "hal/linux/socketcan_can.hpp"

namespace {

using windhover::hal::CanFrame;
using windhover::hal::posix::CanOpenResult;
using windhover::hal::posix::describe;
using windhover::hal::posix::SocketCan;

enum class Mode { kBoth, kResponder, kPinger };

struct Config {
  Mode mode{Mode::kBoth};
  std::string iface{"vcan0"};
  long count{10000};      // measured round trips (responder: echoes before exiting, 0 = no end)
  long warmup{100};       // round trips before measuring
  long timeout_ms{1000};  // wait for one echo
  std::uint32_t ping_id{0x1F0CA001};
  std::uint32_t echo_id{0x1F0CA002};
};

void usage(std::FILE* out) {
  std::fputs(
      "usage: windhover-canping [--responder | --pinger] [--iface NAME] [--count N]\n"
      "                         [--warmup N] [--timeout-ms MS] [--id HEX] [--echo-id HEX]\n"
      "  CAN round-trip benchmark. Without --responder/--pinger it forks a responder and pings\n"
      "  it (two processes on one interface). Defaults: vcan0, 10000 round trips after 100\n"
      "  warm-up ones, 1000 ms per echo, ping id 0x1F0CA001, echo id 0x1F0CA002 (29-bit).\n"
      "  No CAN here? tools/vcan-run -- windhover-canping   runs it inside an emulated kernel.\n",
      out);
}

bool parse_number(const char* text, long minimum, long& value, int base = 10) {
  char* end = nullptr;
  errno = 0;
  const long parsed = std::strtol(text, &end, base);
  if (errno != 0 || end == text || *end != '\0' || parsed < minimum) return false;
  value = parsed;
  return true;
}

bool parse_id(const char* text, std::uint32_t& id) {
  long value = 0;
  if (!parse_number(text, 0, value, 16) || value > static_cast<long>(CanFrame::kExtendedIdMask)) {
    return false;
  }
  id = static_cast<std::uint32_t>(value);
  return true;
}

// Returns 0 when parsed, else the exit status.
int parse(int argc, char** argv, Config& config) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    bool ok = true;
    if (arg == "-h" || arg == "--help") {
      usage(stdout);
      std::exit(0);
    } else if (arg == "--responder") {
      config.mode = Mode::kResponder;
    } else if (arg == "--pinger") {
      config.mode = Mode::kPinger;
    } else if (arg == "--iface" && has_value) {
      config.iface = argv[++i];
    } else if (arg == "--count" && has_value) {
      ok = parse_number(argv[++i], 0, config.count);
    } else if (arg == "--warmup" && has_value) {
      ok = parse_number(argv[++i], 0, config.warmup);
    } else if (arg == "--timeout-ms" && has_value) {
      ok = parse_number(argv[++i], 1, config.timeout_ms);
    } else if (arg == "--id" && has_value) {
      ok = parse_id(argv[++i], config.ping_id);
    } else if (arg == "--echo-id" && has_value) {
      ok = parse_id(argv[++i], config.echo_id);
    } else if (!has_value && (arg == "--iface" || arg == "--count" || arg == "--warmup" || arg == "--timeout-ms" ||
                              arg == "--id" || arg == "--echo-id")) {
      std::fprintf(stderr, "windhover-canping: %s needs a value; see --help\n", arg.c_str());
      return 2;
    } else {
      std::fprintf(stderr, "windhover-canping: unknown option '%s'\n", arg.c_str());
      usage(stderr);
      return 2;
    }
    if (!ok) {
      const char* allowed = arg == "--timeout-ms"                   ? "a whole number of milliseconds, at least 1"
                            : (arg == "--id" || arg == "--echo-id") ? "a 29-bit hexadecimal CAN id, 0 to 1FFFFFFF"
                                                                    : "a whole number, at least 0";
      std::fprintf(stderr, "windhover-canping: bad value '%s' for %s: expected %s\n", argv[i], arg.c_str(), allowed);
      return 2;
    }
  }
  if (config.ping_id == config.echo_id) {
    std::fputs("windhover-canping: --id and --echo-id must differ\n", stderr);
    return 2;
  }
  if (config.mode != Mode::kResponder && config.count == 0) {
    std::fputs("windhover-canping: --count must be at least 1 for pinging\n", stderr);
    return 2;
  }
  return 0;
}

std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

bool open_or_explain(SocketCan& can, const std::string& iface) {
  const CanOpenResult result = can.open(iface.c_str());
  if (!result.ok()) {
    std::fprintf(stderr, "windhover-canping: %s\n", describe(result, iface).c_str());
    return false;
  }
  return true;
}

// Echoes ping frames until `count` echoes (0: until killed). `ready_fd` >= 0 gets one byte once
// the socket is open, so that a forking pinger starts only when no ping can be missed. Three
// system calls per echo (ppoll, recvmsg, send): in user-mode Linux each costs tens of us.
int respond(const Config& config, int ready_fd) {
  SocketCan can;
  if (!open_or_explain(can, config.iface)) return 2;
  if (ready_fd >= 0) {
    const char byte = 'r';
    (void)!write(ready_fd, &byte, 1);
    ::close(ready_fd);
  }
  long echoed = 0;
  CanFrame frame;
  while (config.count == 0 || echoed < config.count) {
    if (!can.wait_readable(-1) || !can.receive(frame) || frame.id != config.ping_id) continue;
    frame.id = config.echo_id;
    if (can.send(frame)) ++echoed;
  }
  return 0;
}

double percentile_us(const std::vector<std::int64_t>& sorted_ns, double fraction) {
  const auto n = sorted_ns.size();
  auto index = static_cast<std::size_t>(fraction * static_cast<double>(n));
  if (index >= n) index = n - 1;
  return static_cast<double>(sorted_ns[index]) / 1000.0;
}

int ping(const Config& config) {
  SocketCan can;
  if (!open_or_explain(can, config.iface)) return 2;

  const long total = config.warmup + config.count;
  std::vector<std::int64_t> rtt_ns;
  rtt_ns.reserve(static_cast<std::size_t>(config.count));
  long lost = 0;
  std::int64_t measured_start = 0;
  CanFrame ping;
  ping.id = config.ping_id;
  ping.dlc = windhover::hal::kClassicMaxDataBytes;
  CanFrame echo;

  for (long i = 0; i < total; ++i) {
    if (i == config.warmup) measured_start = monotonic_ns();
    const auto sequence = static_cast<std::uint32_t>(i);
    std::memcpy(ping.data.data(), &sequence, sizeof sequence);
    const std::int64_t sent_at = monotonic_ns();
    if (!can.send(ping)) {
      ++lost;
      continue;
    }
    // Other traffic (or a late echo) costs another wait for what is left of the timeout.
    const std::int64_t deadline = sent_at + config.timeout_ms * 1'000'000;
    std::int64_t left_us = config.timeout_ms * 1000;
    bool answered = false;
    while (!answered && left_us > 0 && can.wait_readable(left_us)) {
      while (!answered && can.receive(echo)) {
        std::uint32_t echoed_sequence = 0;
        std::memcpy(&echoed_sequence, echo.data.data(), sizeof echoed_sequence);
        answered = echo.id == config.echo_id && echoed_sequence == sequence;
      }
      if (!answered) left_us = (deadline - monotonic_ns()) / 1000;
    }
    const std::int64_t round_trip = monotonic_ns() - sent_at;
    if (!answered) {
      ++lost;
    } else if (i >= config.warmup) {
      rtt_ns.push_back(round_trip);
    }
  }
  const std::int64_t measured_ns = monotonic_ns() - measured_start;

  std::printf("windhover-canping: %s, frame 0x%08" PRIX32 " echoed as 0x%08" PRIX32
              ", 8 data bytes, %ld warm-up + %ld measured round trips, %ld lost\n",
              config.iface.c_str(), config.ping_id, config.echo_id, config.warmup, config.count, lost);
  if (rtt_ns.empty()) {
    std::puts("no round trip completed: is a responder running (windhover-canping --responder)?");
    return 1;
  }
  std::sort(rtt_ns.begin(), rtt_ns.end());
  const double seconds = static_cast<double>(measured_ns) / 1e9;
  const double trips_per_s = static_cast<double>(rtt_ns.size()) / seconds;
  std::printf("round trip [us]: min %.1f  median %.1f  p99 %.1f  max %.1f\n", percentile_us(rtt_ns, 0.0),
              percentile_us(rtt_ns, 0.5), percentile_us(rtt_ns, 0.99), static_cast<double>(rtt_ns.back()) / 1000.0);
  std::printf("rate: %.0f round trips/s = %.0f frames/s on the bus\n", trips_per_s, 2.0 * trips_per_s);
  return lost == 0 ? 0 : 1;
}

// Forks a responder, pings it, then stops it.
int ping_with_own_responder(const Config& config) {
  int ready[2];
  if (pipe(ready) != 0) {
    std::perror("windhover-canping: pipe");
    return 1;
  }
  std::fflush(stdout);
  const pid_t child = fork();
  if (child < 0) {
    std::perror("windhover-canping: fork");
    return 1;
  }
  if (child == 0) {
    ::close(ready[0]);
    Config responder = config;
    responder.count = 0;
    std::_Exit(respond(responder, ready[1]));
  }
  ::close(ready[1]);
  char byte = 0;
  const bool responder_ready = read(ready[0], &byte, 1) == 1;
  ::close(ready[0]);
  const int status = responder_ready ? ping(config) : 2;  // the child said why on stderr
  kill(child, SIGTERM);
  int child_status = 0;
  waitpid(child, &child_status, 0);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  Config config;
  if (const int status = parse(argc, argv, config); status != 0) return status;

  switch (config.mode) {
    case Mode::kResponder:
      return respond(config, -1);
    case Mode::kPinger:
      return ping(config);
    case Mode::kBoth:
      return ping_with_own_responder(config);
  }
  return 2;
}
