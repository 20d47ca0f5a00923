// Cost of Plant::step() per RK4 substep, for each fidelity, with and without disturbances.
// "Time" is per Plant::step() (one 1 ms control period); divide by the substeps counter for the
// cost of one RK4 substep.
#include "sil/plant/disturbance.hpp"
#include "sil/plant/plant.hpp"
#include "sil/plant/wind.hpp"
#include "tests/plant/test_vehicles.hpp"

#include <benchmark/benchmark.h>

namespace windhover::sil {
namespace {

enum class Load { kNone, kPaperAndWind };

void run(benchmark::State& bench, Fidelity fidelity, int substeps, Load load) {
  const control::VehicleParams<double> p = test::iris_params();
  PaperDisturbance paper;
  WindParams w;
  w.steady_m_s = Eigen::Vector3d(3.0, 1.0, 0.0);
  w.turbulence.wind_speed_at_20ft_m_s = kW20Light_m_s;
  WindDisturbance wind(w, p, 1);
  CompositeDisturbance both;
  both.add(paper).add(wind);
  Plant plant(p, fidelity, substeps, load == Load::kNone ? nullptr : &both);
  PlantState s = hover_state(p);
  s.body_rate_rad_s = Eigen::Vector3d(0.1, -0.1, 0.05);
  s.euler_rate_rad_s = s.body_rate_rad_s;
  plant.reset(s);
  ActuatorInput in = hover_input(p);
  in.throttle[0] += 0.01;
  in.wrench[0] = 0.01;
  for (auto _ : bench) {
    plant.step(in, 1e-3);
    benchmark::DoNotOptimize(plant.state());
  }
  bench.counters["substeps"] = substeps;  // Time / substeps = cost of one RK4 substep
}

void BM_NominalStep(benchmark::State& s) { run(s, Fidelity::kNominal, static_cast<int>(s.range(0)), Load::kNone); }
void BM_FullStep(benchmark::State& s) { run(s, Fidelity::kFull, static_cast<int>(s.range(0)), Load::kNone); }
void BM_NominalStepPaperWind(benchmark::State& s) {
  run(s, Fidelity::kNominal, static_cast<int>(s.range(0)), Load::kPaperAndWind);
}
void BM_FullStepPaperWind(benchmark::State& s) {
  run(s, Fidelity::kFull, static_cast<int>(s.range(0)), Load::kPaperAndWind);
}

BENCHMARK(BM_NominalStep)->Arg(1)->Arg(4);
BENCHMARK(BM_FullStep)->Arg(1)->Arg(4);
BENCHMARK(BM_NominalStepPaperWind)->Arg(1);
BENCHMARK(BM_FullStepPaperWind)->Arg(1);

}  // namespace
}  // namespace windhover::sil
