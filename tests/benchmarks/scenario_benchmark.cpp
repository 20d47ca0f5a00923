// Whole scenarios in process: the real-time factor (simulated seconds per wall second), as
// windhover-sim reports it, for figure8 at 1 kHz (full fidelity, wind, mismatch) and for paper at
// the rate it needs. The counter realtime_factor is the figure to read; Time is per whole run.
#include <benchmark/benchmark.h>

#include <chrono>

#include "sil/config/airframe.hpp"
#include "sil/sim/closed_loop.hpp"
#include "sil/sim/gain_file.hpp"

namespace windhover::sil {
namespace {

void run_scenario(benchmark::State& bench, const char* scenario, const char* airframe, double rate_hz) {
  RunConfig cfg;
  cfg.scenario = find_scenario(scenario);
  cfg.airframe_name = airframe;
  cfg.airframe = load_airframe_by_name(airframe).params;
  cfg.gains_name = cfg.scenario.default_gains.empty() ? airframe : cfg.scenario.default_gains;
  cfg.gains = load_gains(find_gains(cfg.gains_name)).config;
  cfg.rate_hz = rate_hz;
  cfg.duration_s = cfg.scenario.duration_s;
  cfg.log_rate_hz = 0.0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  for (auto _ : bench) {
    const auto start = std::chrono::steady_clock::now();
    const Summary s = run_closed_loop(cfg, nullptr);
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    simulated_s += static_cast<double>(s.steps) / rate_hz;
    benchmark::DoNotOptimize(s.rms_error);
  }
  bench.counters["realtime_factor"] = simulated_s / wall_s;
  bench.counters["steps_per_s"] = benchmark::Counter(simulated_s * rate_hz, benchmark::Counter::kIsRate);
}

void BM_Figure8Iris1kHz(benchmark::State& s) { run_scenario(s, "figure8", "iris", 1000.0); }
void BM_Figure8Os41kHz(benchmark::State& s) { run_scenario(s, "figure8", "os4", 1000.0); }
void BM_PaperIris5kHz(benchmark::State& s) { run_scenario(s, "paper", "iris", 5000.0); }

BENCHMARK(BM_Figure8Iris1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Figure8Os41kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperIris5kHz)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace windhover::sil
