// windhover-faultbridge: joins two CAN interfaces (e.g. vcan0 on the flight controller's side and
// vcan1 on the plant's), forwarding every frame both ways, and injects seeded, reproducible faults
// on the way: random and burst loss (of frames or of whole transfers), delay and jitter (order
// kept), duplicates, reordering, corrupted frames (payload bit, toggle, truncation, transfer id) and
// silence windows. The fault model is tools/faultbridge/fault_model.hpp; see --help.
//
//   windhover-faultbridge --a vcan0 --b vcan1 --dir b2a --dtid 20917 --loss 5 --seed 3 --stats s.json
#include <poll.h>
#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hal/linux/posix_clock.hpp"
#include "hal/linux/socketcan_can.hpp"
#include "tools/faultbridge/fault_model.hpp"

namespace {

using namespace windhover;
using namespace windhover::tools::faultbridge;
using hal::posix::SocketCan;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int /*signal*/) { g_stop = 1; }

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Options {
  std::string a{"vcan0"};
  std::string b{"vcan1"};
  FaultSpec spec;
  Selector selector;
  std::uint64_t seed{1};
  double duration_s{0.0};
  std::string stats_file;
  std::string events_file;
  bool quiet{false};
  bool help{false};
};

const char* kUsage =
    "usage: windhover-faultbridge [--a IFACE] [--b IFACE] [fault options]\n"
    "\n"
    "Forwards every extended CAN frame from interface A to B and from B to A (standard, remote and\n"
    "CAN FD frames are counted and dropped: DroneCAN has none), injecting seeded faults on the way.\n"
    "With the same seed and the same traffic it injects the same faults. Runs until SIGINT/SIGTERM\n"
    "or --duration-s, then prints its counters (and writes them to --stats).\n"
    "\n"
    "  --a NAME, --b NAME   the two interfaces (default vcan0 and vcan1); they must differ\n"
    "  --dir DIR            a2b, b2a or both: where the faults apply (default both)\n"
    "  --dtid LIST          only frames of these DroneCAN data type ids, comma-separated (e.g. 20917)\n"
    "  --source N           only frames from node N (0 to 127)\n"
    "  --start-s S          faults begin S seconds after the bridge started (default 0)\n"
    "  --stop-s S           and end at S seconds (default: never); with --loss 100: a silence window\n"
    "  --loss PCT           drop this percentage of matching frames at random (0 to 100)\n"
    "  --burst PCT          chance (percent) that a burst of losses starts at a matching frame\n"
    "  --burst-length N     frames dropped per burst, the first included (1 to 100000, default 10)\n"
    "  --per-transfer       --loss and --burst take whole DroneCAN transfers, decided at their first\n"
    "                       frame (counts are transfers, not frames)\n"
    "  --delay-ms MS        delay every matching frame by MS (0 to 10000)\n"
    "  --jitter-ms MS       plus a uniform random 0..MS (order is kept: a CAN link is FIFO)\n"
    "  --duplicate PCT      send this percentage of matching frames twice\n"
    "  --reorder PCT        hold this percentage back and send it after the next frame\n"
    "  --corrupt PCT        corrupt this percentage of matching frames, with a kind from\n"
    "  --corrupt-kinds LIST payload, toggle, truncate, tid (comma-separated; default all four)\n"
    "  --seed N             seed of the fault draws (default 1)\n"
    "  --duration-s S       stop after S seconds (default: until SIGINT or SIGTERM)\n"
    "  --stats FILE         write the counters as JSON at exit\n"
    "  --events FILE        one line per fault: time_us dir kind ID#DATA\n"
    "  --quiet              no counters on stderr at exit\n"
    "  --help               this text\n"
    "Exit status: 0 after a clean stop, 2 on a bad option or an interface that cannot be opened.\n";

double number(const std::string& option, const std::string& text, double min, double max) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    throw UsageError(option + " expects a number, got '" + text + "'");
  }
  if (v < min || v > max) {
    char range[64];
    std::snprintf(range, sizeof range, "[%g, %g]", min, max);
    throw UsageError(option + " = " + text + " is out of range " + range);
  }
  return v;
}

std::uint64_t whole(const std::string& option, const std::string& text, std::uint64_t min, std::uint64_t max) {
  errno = 0;
  const std::uint64_t v = std::strtoull(text.c_str(), nullptr, 10);
  if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos ||
      errno == ERANGE) {
    throw UsageError(option + " expects a whole number in [" + std::to_string(min) + ", " + std::to_string(max) +
                     "], got '" + text + "'");
  }
  if (v < min || v > max) {
    throw UsageError(option + " = " + text + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) +
                     "]");
  }
  return v;
}

std::vector<std::string> split(const std::string& option, const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) {
      throw UsageError(option + ": empty item in '" + text + "'; give a comma-separated list without spaces");
    }
    items.push_back(item);
    if (comma == std::string::npos) {
      return items;
    }
    start = comma + 1;
  }
}

Options parse(const std::vector<std::string>& args) {
  Options o;
  double start_s = 0.0;
  double stop_s = -1.0;
  bool burst_length_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) {
        throw UsageError(a + " needs a value; see --help");
      }
      return args[++i];
    };
    auto percent = [&]() { return number(a, value(), 0.0, 100.0) / 100.0; };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--a") {
      o.a = value();
    } else if (a == "--b") {
      o.b = value();
    } else if (a == "--dir") {
      const std::string d = value();
      if (d == "a2b" || d == "b2a" || d == "both") {
        o.selector.a_to_b = d != "b2a";
        o.selector.b_to_a = d != "a2b";
      } else {
        throw UsageError("--dir = '" + d + "' is not one of: a2b, b2a, both");
      }
    } else if (a == "--dtid") {
      for (const std::string& item : split(a, value())) {
        o.selector.data_type_ids.push_back(static_cast<std::uint16_t>(whole(a, item, 0, 65535)));
      }
    } else if (a == "--source") {
      o.selector.source_node_id = static_cast<int>(whole(a, value(), 0, 127));
    } else if (a == "--start-s") {
      start_s = number(a, value(), 0.0, 86400.0);
    } else if (a == "--stop-s") {
      stop_s = number(a, value(), 0.0, 86400.0);
    } else if (a == "--loss") {
      o.spec.loss = percent();
    } else if (a == "--burst") {
      o.spec.burst_start = percent();
    } else if (a == "--burst-length") {
      o.spec.burst_length = static_cast<std::uint32_t>(whole(a, value(), 1, 100000));
      burst_length_given = true;
    } else if (a == "--per-transfer") {
      o.spec.per_transfer = true;
    } else if (a == "--delay-ms") {
      o.spec.delay_us = static_cast<std::uint64_t>(std::llround(number(a, value(), 0.0, 10000.0) * 1000.0));
    } else if (a == "--jitter-ms") {
      o.spec.jitter_us = static_cast<std::uint64_t>(std::llround(number(a, value(), 0.0, 10000.0) * 1000.0));
    } else if (a == "--duplicate") {
      o.spec.duplicate = percent();
    } else if (a == "--reorder") {
      o.spec.reorder = percent();
    } else if (a == "--corrupt") {
      o.spec.corrupt = percent();
    } else if (a == "--corrupt-kinds") {
      o.spec.corrupt_kinds.clear();
      for (const std::string& item : split(a, value())) {
        const auto it = std::find(kCorruptKindNames.begin(), kCorruptKindNames.end(), item);
        if (it == kCorruptKindNames.end()) {
          throw UsageError("--corrupt-kinds: '" + item + "' is not one of: payload, toggle, truncate, tid");
        }
        o.spec.corrupt_kinds.push_back(static_cast<CorruptKind>(it - kCorruptKindNames.begin()));
      }
    } else if (a == "--seed") {
      o.seed = whole(a, value(), 0, UINT64_MAX);
    } else if (a == "--duration-s") {
      o.duration_s = number(a, value(), 0.01, 86400.0);
    } else if (a == "--stats") {
      o.stats_file = value();
    } else if (a == "--events") {
      o.events_file = value();
    } else if (a == "--quiet") {
      o.quiet = true;
    } else {
      throw UsageError("unknown option '" + a + "'; see --help");
    }
  }
  if (o.a == o.b) {
    throw UsageError("--a and --b must be two different interfaces (both '" + o.a + "')");
  }
  if (stop_s >= 0.0 && stop_s <= start_s) {
    throw UsageError("--stop-s must be after --start-s");
  }
  if (o.spec.burst_start > 0.0 && !burst_length_given) {
    o.spec.burst_length = 10;
  }
  o.selector.start_us = static_cast<std::uint64_t>(std::llround(start_s * 1e6));
  o.selector.end_us = stop_s >= 0.0 ? static_cast<std::uint64_t>(std::llround(stop_s * 1e6)) : UINT64_MAX;
  return o;
}

// Checks that FILE can be created, without leaving it behind (nothing is written before the run).
void check_writable(const std::string& option, const std::string& file) {
  if (file.empty()) {
    return;
  }
  const std::filesystem::path p(file);
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw UsageError(option + " " + file + ": the folder " + dir.string() + " does not exist; create it first");
  }
  if (std::filesystem::is_directory(p, ec)) {
    throw UsageError(option + " " + file + " is a folder; give a file name");
  }
}

nlohmann::json to_json(const DirectionCounters& c) {
  nlohmann::json corrupted;
  for (std::size_t k = 0; k < c.corrupted.size(); ++k) {
    corrupted[kCorruptKindNames[k]] = c.corrupted[k];
  }
  return {{"received", c.received},
          {"matched", c.matched},
          {"forwarded", c.forwarded},
          {"lost", c.lost},
          {"lost_in_bursts", c.lost_in_bursts},
          {"bursts", c.bursts},
          {"transfers_lost", c.transfers_lost},
          {"duplicated", c.duplicated},
          {"reordered", c.reordered},
          {"corrupted", corrupted}};
}

std::string describe(const char* name, const DirectionCounters& c) {
  char line[400];
  std::snprintf(line, sizeof line,
                "  %s: %llu received, %llu matched, %llu forwarded; lost %llu (%llu in %llu bursts, %llu transfers), "
                "duplicated %llu, reordered %llu, corrupted %llu payload %llu toggle %llu truncate %llu tid\n",
                name, static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.matched),
                static_cast<unsigned long long>(c.forwarded), static_cast<unsigned long long>(c.lost),
                static_cast<unsigned long long>(c.lost_in_bursts), static_cast<unsigned long long>(c.bursts),
                static_cast<unsigned long long>(c.transfers_lost), static_cast<unsigned long long>(c.duplicated),
                static_cast<unsigned long long>(c.reordered), static_cast<unsigned long long>(c.corrupted[0]),
                static_cast<unsigned long long>(c.corrupted[1]), static_cast<unsigned long long>(c.corrupted[2]),
                static_cast<unsigned long long>(c.corrupted[3]));
  return line;
}

class Bridge {
 public:
  Bridge(const Options& o, SocketCan& a, SocketCan& b) : o_(o), model_(o.spec, o.selector, o.seed) {
    sockets_[0] = &a;
    sockets_[1] = &b;
    model_.record_events(!o.events_file.empty());
  }

  void run() {
    const std::uint64_t start_us = clock_.now_ns() / 1000U;
    const std::uint64_t end_us =
        o_.duration_s > 0.0 ? static_cast<std::uint64_t>(std::llround(o_.duration_s * 1e6)) : UINT64_MAX;
    std::vector<Scheduled> out;
    while (g_stop == 0) {
      std::uint64_t now = clock_.now_ns() / 1000U - start_us;
      if (now >= end_us) {
        break;
      }
      // Sleep until a frame arrives or the next release is due (at most 50 ms).
      std::uint64_t wait_us = 50'000;
      for (const std::deque<Scheduled>& q : pending_) {
        if (!q.empty()) {
          wait_us = std::min(wait_us, q.front().release_us > now ? q.front().release_us - now : 0);
        }
      }
      pollfd fds[2] = {{sockets_[0]->fd(), POLLIN, 0}, {sockets_[1]->fd(), POLLIN, 0}};
      const timespec timeout{static_cast<time_t>(wait_us / 1'000'000U), static_cast<long>(wait_us % 1'000'000U) * 1000};
      (void)ppoll(fds, 2, &timeout, nullptr);  // EINTR: the loop looks at g_stop

      now = clock_.now_ns() / 1000U - start_us;
      for (std::size_t d = 0; d < 2; ++d) {
        hal::CanFrame frame;
        // At most kMaxPerTurn frames per side per turn: a flood on one side cannot stop the other.
        for (int n = 0; n < kMaxPerTurn && sockets_[d]->receive(frame); ++n) {
          const std::uint64_t t = frame.timestamp_us >= start_us ? frame.timestamp_us - start_us : now;
          out.clear();
          model_.on_frame(static_cast<Direction>(d), frame, t, out);
          pending_[d].insert(pending_[d].end(), out.begin(), out.end());
        }
        out.clear();
        model_.on_time(static_cast<Direction>(d), now, out);
        pending_[d].insert(pending_[d].end(), out.begin(), out.end());
        release(d, now);
      }
      write_events();
    }
    // Stopping: what is held or delayed goes out now.
    const std::uint64_t now = clock_.now_ns() / 1000U - start_us;
    for (std::size_t d = 0; d < 2; ++d) {
      out.clear();
      model_.flush(static_cast<Direction>(d), now, out);
      pending_[d].insert(pending_[d].end(), out.begin(), out.end());
      release(d, UINT64_MAX);
    }
    write_events();
  }

  [[nodiscard]] const FaultModel& model() const { return model_; }
  [[nodiscard]] std::uint64_t send_failures(std::size_t d) const { return send_failures_[d]; }
  void open_events(std::FILE* f) { events_ = f; }

 private:
  static constexpr int kMaxPerTurn = 256;

  // Sends the frames of direction d (from socket d to the other) that are due.
  void release(std::size_t d, std::uint64_t now) {
    std::deque<Scheduled>& q = pending_[d];
    batch_.clear();
    while (!q.empty() && q.front().release_us <= now) {
      batch_.push_back(q.front().frame);
      q.pop_front();
    }
    if (batch_.empty()) {
      return;
    }
    const std::size_t sent = sockets_[1 - d]->send_batch(batch_);
    send_failures_[d] += batch_.size() - sent;  // the other side's queue was full: dropped, counted
  }

  void write_events() {
    if (events_ == nullptr) {
      return;
    }
    for (const std::string& e : model_.take_events()) {
      std::fputs(e.c_str(), events_);
      std::fputc('\n', events_);
    }
  }

  const Options& o_;
  FaultModel model_;
  hal::posix::MonotonicClock clock_;
  std::array<SocketCan*, 2> sockets_{};
  std::array<std::deque<Scheduled>, 2> pending_;
  std::array<std::uint64_t, 2> send_failures_{};
  std::vector<hal::CanFrame> batch_;
  std::FILE* events_{nullptr};
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(std::vector<std::string>(argv + 1, argv + argc));
    if (o.help) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    check_writable("--stats", o.stats_file);
    check_writable("--events", o.events_file);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "windhover-faultbridge: %s\n", e.what());
    return 2;
  }
  hal::posix::SocketCanOptions socket_options;
  socket_options.receive_buffer_bytes = 4 << 20;  // a burst from the plant must not overflow us
  SocketCan a;
  SocketCan b;
  for (auto [can, name] : {std::pair{&a, &o.a}, std::pair{&b, &o.b}}) {
    const hal::posix::CanOpenResult r = can->open(name->c_str(), socket_options);
    if (!r.ok()) {
      std::fprintf(stderr, "windhover-faultbridge: %s\n", hal::posix::describe(r, *name).c_str());
      return 2;
    }
  }
  std::FILE* events = nullptr;
  if (!o.events_file.empty()) {
    events = std::fopen(o.events_file.c_str(), "w");
    if (events == nullptr) {
      std::fprintf(stderr, "windhover-faultbridge: cannot create %s: %s\n", o.events_file.c_str(),
                   std::strerror(errno));
      return 2;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!o.quiet) {
    std::fprintf(stderr, "windhover-faultbridge: %s <-> %s, seed %llu\n", o.a.c_str(), o.b.c_str(),
                 static_cast<unsigned long long>(o.seed));
  }
  Bridge bridge(o, a, b);
  bridge.open_events(events);
  bridge.run();
  if (events != nullptr) {
    std::fclose(events);
  }
  const DirectionCounters& ab = bridge.model().counters(Direction::kAToB);
  const DirectionCounters& ba = bridge.model().counters(Direction::kBToA);
  if (!o.quiet) {
    std::fprintf(stderr,
                 "windhover-faultbridge: stopped\n%s%s  send failures: a2b %llu, b2a %llu; dropped as not "
                 "extended data frames: %s %llu, %s %llu\n",
                 describe("a2b", ab).c_str(), describe("b2a", ba).c_str(),
                 static_cast<unsigned long long>(bridge.send_failures(0)),
                 static_cast<unsigned long long>(bridge.send_failures(1)), o.a.c_str(),
                 static_cast<unsigned long long>(a.counters().rx_malformed), o.b.c_str(),
                 static_cast<unsigned long long>(b.counters().rx_malformed));
  }
  if (!o.stats_file.empty()) {
    nlohmann::json j = {
        {"a", o.a},
        {"b", o.b},
        {"seed", o.seed},
        {"a2b", to_json(ab)},
        {"b2a", to_json(ba)},
        {"send_failures", {{"a2b", bridge.send_failures(0)}, {"b2a", bridge.send_failures(1)}}},
        {"not_extended_dropped", {{"a", a.counters().rx_malformed}, {"b", b.counters().rx_malformed}}},
        {"rx_kernel_dropped", {{"a", a.counters().rx_kernel_dropped}, {"b", b.counters().rx_kernel_dropped}}}};
    const std::string tmp = o.stats_file + ".partial";
    {
      std::ofstream s(tmp);
      s << j.dump(2) << "\n";
    }
    std::error_code ec;
    std::filesystem::rename(tmp, o.stats_file, ec);
    if (ec) {
      std::fprintf(stderr, "windhover-faultbridge: cannot write %s: %s\n", o.stats_file.c_str(), ec.message().c_str());
      return 1;
    }
  }
  return 0;
}
