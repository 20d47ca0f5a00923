// Plant::step() and SensorModel::measure() must not touch the heap (whole scenarios run hundreds of
// thousands of steps per second). A counting global operator new checks it, in a binary of its own.
#include "sil/plant/disturbance.hpp"
#include "sil/plant/plant.hpp"
#include "sil/plant/sensor_model.hpp"
#include "sil/plant/wind.hpp"
#include "tests/plant/test_vehicles.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*size*/) noexcept { std::free(p); }

namespace windhover::sil {
namespace {

TEST(PlantNoAlloc, StepAndMeasureDoNotAllocateInEitherFidelity) {
  const control::VehicleParams<double> p = test::iris_params();
  PaperDisturbance paper;
  WindParams w;
  w.steady_m_s = Eigen::Vector3d(4.0, 0.0, 0.0);
  w.turbulence.wind_speed_at_20ft_m_s = kW20Moderate_m_s;
  w.gusts.push_back(DiscreteGust{});
  w.center_of_pressure_body_m = Eigen::Vector3d(0.0, 0.0, 0.03);
  WindDisturbance wind(w, p, 5);
  CompositeDisturbance both;
  both.add(paper).add(wind);
  SensorNoise noise;
  noise.attitude_rad = 0.01;
  for (Fidelity fidelity : {Fidelity::kNominal, Fidelity::kFull}) {
    Plant plant(p, fidelity, 4, &both);
    SensorModel sensor(noise, 3, 1, fidelity);
    plant.reset(hover_state(p));
    const ActuatorInput in = hover_input(p);
    const long before = g_allocations.load();
    for (int k = 0; k < 1000; ++k) {
      plant.step(in, 1e-3);
      const control::VehicleState m = sensor.measure(plant.state());
      ASSERT_TRUE(m.attitude_rad.allFinite());
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << "fidelity " << static_cast<int>(fidelity);
  }
  // The counter works: a vector push does allocate.
  const long before = g_allocations.load();
  std::vector<int> v;
  v.push_back(1);
  EXPECT_GT(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace windhover::sil
