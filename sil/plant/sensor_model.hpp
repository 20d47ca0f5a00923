// What the controller reads: the plant state turned into control::VehicleState (float), with
// optional Gaussian noise and a delay of whole control steps. Seeded, so every run repeats.
#pragma once

#include "firmware/control/types.hpp"
#include "sil/plant/plant_types.hpp"
#include "sil/plant/random.hpp"

#include <array>
#include <cstdint>

namespace windhover::sil {

// Standard deviations of independent white Gaussian noise on each component (0: exact).
struct SensorNoise {
  double attitude_rad{0.0};
  double body_rate_rad_s{0.0};
  double position_m{0.0};
  double velocity_m_s{0.0};
  double rotor_speed_rad_s{0.0};
};

template <typename Noise, typename F>
constexpr void for_each_sensor_noise_field(Noise& n, F&& f) {
  f("attitude_rad", n.attitude_rad, 0.0, 1.0);
  f("body_rate_rad_s", n.body_rate_rad_s, 0.0, 10.0);
  f("position_m", n.position_m, 0.0, 10.0);
  f("velocity_m_s", n.velocity_m_s, 0.0, 10.0);
  f("rotor_speed_rad_s", n.rotor_speed_rad_s, 0.0, 1000.0);
}

class SensorModel {
 public:
  static constexpr int kMaxDelaySteps = 64;

  // rotor_speed_valid is true for kFull (rotor speeds are integrated states there, as ESC telemetry
  // would report them) and false for kNominal. Throws std::invalid_argument for a delay outside
  // [0, kMaxDelaySteps] or a negative or non-finite noise level.
  SensorModel(const SensorNoise& noise, int delay_steps, std::uint64_t seed, Fidelity fidelity);

  // Empties the delay line and reseeds the noise: a reset run repeats exactly.
  void reset();

  // Call once per control step. Returns the measurement taken delay_steps calls ago; during the
  // first delay_steps calls (nothing that old exists yet) it returns the first measurement. Noise is
  // drawn when the measurement is taken, so it does not depend on the delay. Yaw is passed on as the
  // plant integrates it (not wrapped).
  [[nodiscard]] control::VehicleState measure(const PlantState& truth);

  [[nodiscard]] int delay_steps() const { return delay_steps_; }

 private:
  [[nodiscard]] float noisy(double value, double sigma);

  SensorNoise noise_;
  int delay_steps_;
  std::uint64_t seed_;
  bool rotor_speed_valid_;
  Rng rng_;
  std::array<control::VehicleState, kMaxDelaySteps + 1> ring_{};
  int head_{0};   // index of the newest measurement
  int count_{0};  // measurements stored, up to ring_.size()
};

}  // namespace windhover::sil
