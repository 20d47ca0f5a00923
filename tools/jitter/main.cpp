// windhover-jitter: runs the Linux flight loop (FlightLoop on the POSIX clock, clock_nanosleep on
// absolute deadlines, SCHED_FIFO and mlockall when allowed) at 400 Hz, 1, 2, 4 and 8 kHz for a set
// time, and next to each run a bare clock_nanosleep loop at the same rate, measured the same way in
// the same process: that bare loop is this machine's limit, and the ratio is the figure to quote.
//
//   windhover-jitter [--seconds S] [--rates 400,1000,2000,4000,8000]
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/app/flight_loop.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/linux/realtime.hpp"
#include "hal/memory/memory_hal.hpp"
#include "sil/config/airframe.hpp"
#include "sil/missions/mission_player.hpp"
#include "sil/sim/gain_file.hpp"

namespace {

using namespace windhover;

// The Linux loop with the state produced in memory each period (what a local estimator would do):
// the flight code, the clock and the scheduling are the real ones.
struct JitterBoard {
  hal::posix::MonotonicClock clock;
  hal::memory::MemoryStateInput state;
  hal::memory::MemoryEsc esc;
  hal::memory::MemoryArming arming;
  hal::memory::MemoryTelemetry<app::TelemetryRecord> telemetry;
  std::uint64_t step{0};

  void service(std::uint64_t now_us) {
    hal::StateSample s;
    s.timestamp_us = now_us;
    s.valid = true;
    const float t = static_cast<float>(step++) * 1e-3F;
    s.position_m = {0.01F * std::sin(t), 0.01F * std::cos(t), 1.5F};
    s.attitude_rad = {0.01F * std::sin(3.0F * t), 0.01F * std::cos(3.0F * t), 0.0F};
    state.publish(s);
  }
};

struct Percentiles {
  double p50_us{0}, p90_us{0}, p99_us{0}, max_us{0};
};

Percentiles percentiles(const app::TimingStats& s) {
  return {static_cast<double>(s.histogram.quantile_ns(0.5)) / 1e3,
          static_cast<double>(s.histogram.quantile_ns(0.9)) / 1e3,
          static_cast<double>(s.histogram.quantile_ns(0.99)) / 1e3, static_cast<double>(s.max_ns) / 1e3};
}

// A bare loop: sleep to the absolute deadline, record how late the wake-up was.
app::TimingStats bare_loop(double rate_hz, double seconds) {
  hal::posix::MonotonicClock clock;
  const auto period = static_cast<std::uint64_t>(1e9 / rate_hz);
  const auto steps = static_cast<std::uint64_t>(seconds * rate_hz);
  app::TimingStats stats;
  std::uint64_t deadline = clock.now_ns() + period;
  for (std::uint64_t i = 0; i < steps; ++i) {
    clock.sleep_until_ns(deadline);
    const std::uint64_t now = clock.now_ns();
    stats.add(now > deadline ? now - deadline : 0);
    deadline += period;
    if (now > deadline + period) {
      deadline = now + period;
    }
  }
  return stats;
}

int usage(const char* why) {
  std::fprintf(
      stderr,
      "windhover-jitter: %s\nusage: windhover-jitter [--seconds S (0.1..600)] [--rates HZ,HZ,... (100..8000)]\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 3.0;
  std::vector<double> rates{400, 1000, 2000, 4000, 8000};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: windhover-jitter [--seconds S] [--rates 400,1000,2000,4000,8000]\n"
          "Runs the flight loop on the Linux clock at each rate for S seconds, then a bare clock_nanosleep loop\n"
          "at the same rate, and prints the period-error percentiles of both and their ratio.\n");
      return 0;
    }
    if (a != "--seconds" && a != "--rates") {
      return usage(("unknown option '" + a + "'").c_str());
    }
    if (i + 1 >= argc) {
      return usage((a + " needs a value").c_str());
    }
    const std::string v = argv[++i];
    if (a == "--seconds") {
      char* end = nullptr;
      seconds = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(seconds >= 0.1 && seconds <= 600)) {
        return usage(("--seconds = '" + v + "' is not a number in [0.1, 600]").c_str());
      }
    } else if (a == "--rates") {
      rates.clear();
      std::size_t pos = 0;
      while (pos <= v.size()) {
        const std::size_t comma = v.find(',', pos);
        const std::string item = v.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        char* end = nullptr;
        const double r = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !(r >= 100 && r <= 8000)) {
          return usage(("--rates: '" + item + "' is not a rate in [100, 8000] Hz").c_str());
        }
        rates.push_back(r);
        if (comma == std::string::npos) {
          break;
        }
        pos = comma + 1;
      }
    } else {
      return usage(("unknown option '" + a + "'").c_str());
    }
  }

  const hal::posix::RealtimeResult rt = hal::posix::enter_realtime(80);
  std::printf("%s\n", rt.message.c_str());
  control::VehicleParams<float> nominal;
  control::ControllerConfig gains;
  try {
    nominal = sil::load_airframe_by_name("iris").params.cast<float>();
    gains = sil::load_gains(sil::find_gains("iris")).config;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "windhover-jitter: %s\n", e.what());
    return 2;
  }

  std::printf("\nperiod error = how late each step started after its absolute deadline (us); %.1f s per rate\n",
              seconds);
  std::printf(
      "| rate Hz | loop p50 | loop p90 | loop p99 | loop max | bare p50 | bare p90 | bare p99 | bare max | p99 ratio | "
      "exec p50 | overruns |\n");
  std::printf(
      "|--------:|---------:|---------:|---------:|---------:|---------:|---------:|---------:|---------:|----------:|-"
      "--------:|---------:|\n");
  for (double rate : rates) {
    static JitterBoard board;
    static app::FlightLoop<JitterBoard, missions::MissionPlayer> loop(
        board, missions::MissionPlayer(missions::Mission::kHold));
    app::LoopConfig config;
    config.rate_hz = static_cast<float>(rate);
    const control::ConfigIssue issue = loop.configure(nominal, gains, config);
    if (!issue.ok()) {
      std::fprintf(stderr, "windhover-jitter: configuration rejected: %s\n", issue.key);
      return 2;
    }
    board.arming.request(hal::ArmRequest::kArm);
    const volatile bool stop = false;
    loop.run(stop, static_cast<std::uint64_t>(seconds * rate));
    board.arming.request(hal::ArmRequest::kDisarm);
    loop.step(board.clock.now_ns());
    const Percentiles l = percentiles(loop.supervisor().period_error());
    const app::TimingStats bare = bare_loop(rate, seconds);
    const Percentiles b = percentiles(bare);
    std::printf("| %7.0f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %8.1f | %9.2f | %8.2f | %8llu |\n",
                rate, l.p50_us, l.p90_us, l.p99_us, l.max_us, b.p50_us, b.p90_us, b.p99_us, b.max_us,
                b.p99_us > 0 ? l.p99_us / b.p99_us : 0.0,
                static_cast<double>(loop.supervisor().execution().histogram.quantile_ns(0.5)) / 1e3,
                static_cast<unsigned long long>(loop.supervisor().overruns()));
  }
  std::printf("\npercentiles come from a histogram with 8 bins per octave: each is at most 9%% above the true value\n");
  return 0;
}
