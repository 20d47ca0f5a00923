// control::PidCascade::step() allocates nothing (firmware rule: no heap after start-up). Replaces
// the global operator new to count allocations, so it is a test binary of its own.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "firmware/control/pid_cascade.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*size*/) noexcept { std::free(p); }

namespace windhover::control {
namespace {

TEST(PidCascadeNoAlloc, ConfigureResetAndStepDoNotAllocate) {
  VehicleParams<float> p;
  p.mass_kg = 1.5F;
  p.inertia_x_kg_m2 = 0.029125F;
  p.inertia_y_kg_m2 = 0.029125F;
  p.inertia_z_kg_m2 = 0.055225F;
  p.rotor_inertia_kg_m2 = 2.74e-5F;
  p.arm_length_m = 0.247F;
  p.frame = FrameType::kX;
  p.thrust_coeff_N_s2 = 5.84e-6F;
  p.torque_coeff_Nm_s2 = 3.504e-7F;
  p.rotor_speed_min_rad_s = 100.0F;
  p.rotor_speed_max_rad_s = 1100.0F;
  p.motor_ke_V_s_rad = 0.007758F;
  p.motor_resistance_ohm = 0.0368F;
  p.battery_voltage_V = 11.1F;
  PidConfig c;
  c.rate[0] = RateAxisGains{48.0F, 25.75F, 0.0F, 0.0F, 25.2F};
  c.rate[1] = c.rate[0];
  c.rate[2] = RateAxisGains{19.0F, 5.1F, 0.0F, 0.0F, 4.57F};
  static PidCascade pid;  // not on the heap either
  VehicleState s;
  s.position_m = Vec3f(0.3F, -0.2F, 1.0F);
  s.body_rate_rad_s = Vec3f(0.5F, -0.4F, 0.2F);
  s.attitude_rad = Vec3f(0.1F, 0.05F, 0.3F);
  Setpoint sp;
  sp.x = {1.0F, 0.5F, 0.2F};
  sp.z.pos = 1.5F;
  sp.yaw = {0.5F, 0.1F, 0.0F};

  const long before = g_allocations.load();
  ASSERT_TRUE(pid.configure(p, c, 1000.0F).ok());
  pid.reset();
  float sum = 0.0F;
  for (int k = 0; k < 1000; ++k) {
    sum += pid.step(s, sp).demand.thrust_N;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(sum, 0.0F);
}

}  // namespace
}  // namespace windhover::control
